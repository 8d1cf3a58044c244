find_package(GTest REQUIRED)

# `cmake --build ... --target unit_tests` builds only the binaries labelled
# unit (tests/run.sh runs them under the sanitizers without building the rest).
add_custom_target(unit_tests)

# One test binary per library (STYLE.md habit 7), registered with ctest under
# the given labels.
function(wellclear_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main GTest::gmock)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  if("unit" IN_LIST ARG_LABELS)
    add_dependencies(unit_tests ${name})
  endif()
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
add_subdirectory(browser)
add_subdirectory(docker)
add_subdirectory(record)
add_subdirectory(service)
add_subdirectory(security)
add_subdirectory(faults)
add_subdirectory(soak)

if(WELLCLEAR_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
