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

# A fuzz.sh of a test directory (it builds its libFuzzer targets with clang
# and runs each for 30 s), label fuzz; nothing when clang++ is missing.
find_program(CLANGXX clang++)
function(wellclear_add_fuzz_test name)
  cmake_parse_arguments(ARG "" "SECONDS;TIMEOUT" "" ${ARGN})
  if(NOT ARG_SECONDS)
    set(ARG_SECONDS 30)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(CLANGXX)
    add_test(NAME ${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh ${CMAKE_CURRENT_BINARY_DIR}/fuzz ${ARG_SECONDS})
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${ARG_TIMEOUT}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

# A test of real wellclear processes (DESIGN.md §3, network rule): every
# process on the loopback configuration, on a DDS domain of this test's own
# so that concurrent test binaries stay apart. SERVICES are the executables
# it starts (wellclear-agent → WELLCLEAR_AGENT_EXE, built before the test);
# SOURCE_DIR defines WELLCLEAR_SOURCE_DIR for the shipped configs and
# scenarios; DEFINITIONS are any further compile definitions.
function(wellclear_add_process_test name)
  cmake_parse_arguments(ARG "SOURCE_DIR" "DOMAIN;TIMEOUT"
    "SOURCES;LIBRARIES;LABELS;SERVICES;DEFINITIONS" ${ARGN})
  wellclear_add_test(${name} SOURCES ${ARG_SOURCES}
    LIBRARIES wellclear_integration_support ${ARG_LIBRARIES} LABELS ${ARG_LABELS})
  set(definitions ${ARG_DEFINITIONS})
  if(ARG_SOURCE_DIR)
    list(APPEND definitions WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  foreach(service IN LISTS ARG_SERVICES)
    string(REPLACE "wellclear-" "" short ${service})
    string(TOUPPER ${short} short)
    list(APPEND definitions WELLCLEAR_${short}_EXE="$<TARGET_FILE:${service}>")
  endforeach()
  if(definitions)
    target_compile_definitions(${name} PRIVATE ${definitions})
  endif()
  if(ARG_SERVICES)
    add_dependencies(${name} ${ARG_SERVICES})
  endif()
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=${ARG_DOMAIN}"
    TIMEOUT ${ARG_TIMEOUT})
endfunction()

# Libraries first, in dependency order (libs/CMakeLists.txt), then the
# process-level tests and the deployment checks.
foreach(dir core avoidance guidance sim geo net feeds mavlink tracking monitor config bus integration vehicle_agent
    surveillance browser docker record service security faults soak docs)
  add_subdirectory(${dir})
endforeach()

if(WELLCLEAR_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
