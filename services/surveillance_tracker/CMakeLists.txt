add_library(wellclear_tracker_app tracker_config.cpp feed_sources.cpp surveillance_tracker_app.cpp)
target_include_directories(wellclear_tracker_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_tracker_app
  PUBLIC wellclear::tracking wellclear::feeds wellclear::geo wellclear::core wellclear::bus spdlog::spdlog
  PRIVATE wellclear::service wellclear::config wellclear::proto PkgConfig::HTTPLIB)

add_executable(wellclear-tracker main.cpp)
target_link_libraries(wellclear-tracker PRIVATE wellclear_tracker_app wellclear::service)
