find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(wellclear_topic_tool_app topic_tool_app.cpp)
target_include_directories(wellclear_topic_tool_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_topic_tool_app
  PUBLIC wellclear::bus CLI11::CLI11 PRIVATE wellclear::service_main spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(wellclear-topic main.cpp)
target_link_libraries(wellclear-topic PRIVATE wellclear_topic_tool_app wellclear::service_main)
