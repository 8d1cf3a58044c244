# The dashboard (web/, written by hand, no build step) is embedded into the
# binary: embed_web.cmake turns every file into bytes of web_assets.cpp.
file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
list(SORT web_files)
set(web_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(OUTPUT ${web_assets_cpp}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${web_assets_cpp}" "-DFILES=${web_files}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the dashboard (${CMAKE_CURRENT_SOURCE_DIR}/web)"
  VERBATIM)

wellclear_add_service(wellclear-monitor wellclear_monitor_app
  SOURCES monitor_config.cpp snapshot.cpp metrics.cpp dashboard_state.cpp dashboard_server.cpp
    verdict.cpp
    alert_history.cpp replay_session.cpp conflict_monitor_app.cpp ${web_assets_cpp}
  PUBLIC wellclear::monitor wellclear::web wellclear::geo wellclear::record PkgConfig::SQLITE3)
