# wellclear_add_service(EXE APP SOURCES ... PUBLIC ... [PRIVATE ...]): a DDS
# service: its app library APP (what the tests link: the service's files,
# linked with the service runtime, config and Protobuf) and the executable EXE
# of main.cpp.
function(wellclear_add_service exe app)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${app} ${ARG_SOURCES})
  target_include_directories(${app} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${app}
    PUBLIC ${ARG_PUBLIC} wellclear::core wellclear::bus spdlog::spdlog
    PRIVATE wellclear::service wellclear::config wellclear::proto ${ARG_PRIVATE})
  add_executable(${exe} main.cpp)
  target_link_libraries(${exe} PRIVATE ${app} wellclear::service)
endfunction()

add_subdirectory(offline_sim)
add_subdirectory(conflict_monitor)
add_subdirectory(surveillance_tracker)
add_subdirectory(topic_tool)
add_subdirectory(traffic)
add_subdirectory(vehicle_agent)
add_subdirectory(recorder)
