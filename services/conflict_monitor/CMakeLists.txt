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

add_library(wellclear_monitor_app monitor_config.cpp snapshot.cpp metrics.cpp
  dashboard_state.cpp dashboard_server.cpp conflict_monitor_app.cpp ${web_assets_cpp})
target_include_directories(wellclear_monitor_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_monitor_app
  PUBLIC wellclear::monitor wellclear::core wellclear::bus wellclear::web spdlog::spdlog
  PRIVATE wellclear::service wellclear::config wellclear::proto)

add_executable(wellclear-monitor main.cpp)
target_link_libraries(wellclear-monitor PRIVATE wellclear_monitor_app wellclear::service)
