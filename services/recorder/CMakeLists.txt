# wellclear-record and wellclear-replay (issue 8, recording): thin mains over
# one app library that the tests link.
add_library(wellclear_recorder_app topic_selection.cpp record_app.cpp replay_app.cpp cli.cpp)
target_include_directories(wellclear_recorder_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_recorder_app
  PUBLIC wellclear::record wellclear::bus wellclear::service_main CLI11::CLI11 spdlog::spdlog)

add_executable(wellclear-record record_main.cpp)
target_link_libraries(wellclear-record PRIVATE wellclear_recorder_app)

add_executable(wellclear-replay replay_main.cpp)
target_link_libraries(wellclear-replay PRIVATE wellclear_recorder_app)
