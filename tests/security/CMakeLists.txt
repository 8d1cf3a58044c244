# DDS Security (issue 10): the demo PKI and its same-CA check
# (deploy/security/*.sh), and real services with security on against three
# attackers. Label security; domains 54 and 55.
add_test(NAME security_pki_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pki_test.sh
  --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(security_pki_test PROPERTIES LABELS security TIMEOUT 180)

wellclear_add_test(security_integration_test SOURCES security_integration_test.cpp
  LIBRARIES wellclear_integration_support PkgConfig::HTTPLIB LABELS security)
target_compile_definitions(security_integration_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WELLCLEAR_MONITOR_EXE="$<TARGET_FILE:wellclear-monitor>"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TRAFFIC_EXE="$<TARGET_FILE:wellclear-traffic>"
  WELLCLEAR_TRACKER_EXE="$<TARGET_FILE:wellclear-tracker>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>")
add_dependencies(security_integration_test
  wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic)
set_tests_properties(security_integration_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=54"
  TIMEOUT 240)
