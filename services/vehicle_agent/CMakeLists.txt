add_library(wellclear_agent_app agent_config.cpp backend.cpp vehicle_agent_app.cpp)
target_include_directories(wellclear_agent_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_agent_app
  PUBLIC wellclear::guidance wellclear::avoidance wellclear::core wellclear::bus spdlog::spdlog
  PRIVATE wellclear::service wellclear::config wellclear::proto)

add_executable(wellclear-agent main.cpp)
target_link_libraries(wellclear-agent PRIVATE wellclear_agent_app wellclear::service)
