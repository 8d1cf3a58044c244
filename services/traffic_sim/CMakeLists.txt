add_library(wellclear_traffic_app traffic_config.cpp sbs_emitter.cpp traffic_sim_app.cpp)
target_include_directories(wellclear_traffic_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_traffic_app
  PUBLIC wellclear::sim wellclear::feeds wellclear::geo wellclear::core wellclear::bus spdlog::spdlog
  PRIVATE wellclear::service wellclear::config wellclear::proto)

add_executable(wellclear-traffic main.cpp)
target_link_libraries(wellclear-traffic PRIVATE wellclear_traffic_app wellclear::service)
