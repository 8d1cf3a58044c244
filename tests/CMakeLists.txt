find_package(GTest REQUIRED)

# One test binary per library (STYLE.md habit 7), registered with ctest under
# the given labels.
function(wellclear_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main GTest::gmock)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(core)
add_subdirectory(avoidance)
add_subdirectory(sim)
add_subdirectory(geo)
add_subdirectory(feeds)
add_subdirectory(tracking)
add_subdirectory(monitor)
add_subdirectory(config)
add_subdirectory(bus)
add_subdirectory(integration)
add_subdirectory(vehicle_agent)
add_subdirectory(surveillance)
add_subdirectory(record)

if(WELLCLEAR_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
