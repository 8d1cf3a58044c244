wellclear_add_test(monitor_test SOURCES geometry_test.cpp pairs_test.cpp monitor_test.cpp
  LIBRARIES wellclear::monitor LABELS unit)

# The service's pieces without DDS: config file, query parsing, metrics text, snapshot.
wellclear_add_test(monitor_service_test SOURCES service_test.cpp
  LIBRARIES wellclear_monitor_app LABELS unit)
target_compile_definitions(monitor_service_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real processes on the loopback configuration (issue 8): the encounter with
# and without avoidance, /metrics; the HTTP API, late start, errors.
set(monitor_it_env
  "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
foreach(it encounter http)
  wellclear_add_test(monitor_${it}_integration_test SOURCES ${it}_integration_test.cpp
    LIBRARIES wellclear_integration_support wellclear::avoidance PkgConfig::HTTPLIB
    LABELS integration)
  target_compile_definitions(monitor_${it}_integration_test PRIVATE
    WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WELLCLEAR_MONITOR_EXE="$<TARGET_FILE:wellclear-monitor>"
    WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
    WELLCLEAR_TRAFFIC_EXE="$<TARGET_FILE:wellclear-traffic>"
    WELLCLEAR_TRACKER_EXE="$<TARGET_FILE:wellclear-tracker>"
    WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>")
  add_dependencies(monitor_${it}_integration_test
    wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic)
endforeach()
set_tests_properties(monitor_encounter_integration_test PROPERTIES
  ENVIRONMENT "${monitor_it_env};WELLCLEAR_TEST_DOMAIN=50" TIMEOUT 180)
set_tests_properties(monitor_http_integration_test PROPERTIES
  ENVIRONMENT "${monitor_it_env};WELLCLEAR_TEST_DOMAIN=51" TIMEOUT 120)
