wellclear_add_test(monitor_test SOURCES geometry_test.cpp pairs_test.cpp well_clear_test.cpp monitor_test.cpp
  vertical_test.cpp shard_test.cpp
  LIBRARIES wellclear::monitor LABELS unit)

# The service's pieces without DDS: config file, query parsing, metrics text,
# snapshot, the alert history's database, the browser replay's session.
wellclear_add_test(monitor_service_test SOURCES service_test.cpp history_test.cpp replay_session_test.cpp
  LIBRARIES wellclear_monitor_app LABELS unit)
target_include_directories(monitor_service_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(monitor_service_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real processes on the loopback configuration (issue 8): the encounter with
# and without avoidance, /metrics; the HTTP API, late start, errors; the
# vertical axis with ADS-B aircraft above and at the layer (ASTM F3442); the
# alert history (SIGKILL, token, acknowledgement, a damaged database).
foreach(it encounter:50:180 http:51:120 vertical:63:180 history:71:120)
  string(REPLACE ":" ";" parts ${it})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  list(GET parts 2 timeout)
  wellclear_add_process_test(monitor_${name}_integration_test
    SOURCES ${name}_integration_test.cpp SOURCE_DIR
    LIBRARIES wellclear::avoidance wellclear::net PkgConfig::HTTPLIB LABELS integration
    SERVICES wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic
    DOMAIN ${domain} TIMEOUT ${timeout})
endforeach()
target_link_libraries(monitor_history_integration_test PRIVATE PkgConfig::SQLITE3)

# The verdict (/api/verdict) through docker/verdict.sh against a real
# monitor and wellclear-topic publishers (issue 27).
add_test(NAME monitor_verdict_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verdict_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(monitor_verdict_test PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=66")
