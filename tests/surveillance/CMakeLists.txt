# wellclear-traffic + wellclear-tracker + wellclear-agent as real processes on
# the loopback configuration (issue 6), and the two services' configuration.
wellclear_add_test(surveillance_config_test SOURCES surveillance_config_test.cpp
  LIBRARIES wellclear_traffic_app wellclear_tracker_app LABELS unit)
target_compile_definitions(surveillance_config_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

wellclear_add_test(surveillance_integration_test SOURCES surveillance_integration_test.cpp
  LIBRARIES wellclear_integration_support LABELS integration)
target_compile_definitions(surveillance_integration_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TRAFFIC_EXE="$<TARGET_FILE:wellclear-traffic>"
  WELLCLEAR_TRACKER_EXE="$<TARGET_FILE:wellclear-tracker>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>")
add_dependencies(surveillance_integration_test
  wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic)
set_tests_properties(surveillance_integration_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=47"
  TIMEOUT 180)

# SBS-1 over TCP, captures, aircraft.json over HTTP into a real tracker (issue 7).
wellclear_add_test(feeds_integration_test SOURCES feeds_integration_test.cpp
  LIBRARIES wellclear_integration_support wellclear::feeds wellclear::geo PkgConfig::HTTPLIB
  LABELS integration)
target_compile_definitions(feeds_integration_test PRIVATE
  WELLCLEAR_TRAFFIC_EXE="$<TARGET_FILE:wellclear-traffic>"
  WELLCLEAR_TRACKER_EXE="$<TARGET_FILE:wellclear-tracker>")
add_dependencies(feeds_integration_test wellclear-traffic wellclear-tracker)
set_tests_properties(feeds_integration_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=48"
  TIMEOUT 240)
