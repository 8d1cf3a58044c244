set(loopback_xml "${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

wellclear_add_test(bus_test
  SOURCES conversion_test.cpp validation_test.cpp json_test.cpp dds_test.cpp sectored_test.cpp cdr_test.cpp
          loopback_env.cpp
  LIBRARIES wellclear::bus LABELS unit)
target_compile_definitions(bus_test PRIVATE WELLCLEAR_LOOPBACK_XML="${loopback_xml}")
# Every DDS test runs on the loopback configuration (the binary sets it too)
# and on its own domain, so that concurrent test binaries stay apart.
set_tests_properties(bus_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${loopback_xml};WELLCLEAR_TEST_DOMAIN=42"
  TIMEOUT 120)

# The same binary under valgrind: samples own and free their strings and
# sequences, and nothing is deleted twice when a participant goes first.
find_program(VALGRIND_EXECUTABLE valgrind)
if(VALGRIND_EXECUTABLE AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")  # valgrind cannot run ASan binaries
  add_test(NAME bus_test_valgrind
    COMMAND ${VALGRIND_EXECUTABLE} --error-exitcode=1 --leak-check=full
            $<TARGET_FILE:bus_test>)
  set_tests_properties(bus_test_valgrind PROPERTIES
    LABELS unit
    ENVIRONMENT "CYCLONEDDS_URI=file://${loopback_xml};WELLCLEAR_TEST_DOMAIN=43"
    TIMEOUT 300)
endif()

# The readers' CDR decoder under libFuzzer (tests/bus/fuzz.sh), label fuzz.
wellclear_add_fuzz_test(bus_fuzz SECONDS 10 TIMEOUT 300)
