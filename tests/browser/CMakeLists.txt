# The dashboard in headless Chromium against a real demo (issue 8): real
# processes on the loopback configuration, on this test's own domain.
wellclear_add_test(dashboard_browser_test SOURCES dashboard_test.cpp
  LIBRARIES wellclear_integration_support PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  LABELS browser)
target_compile_definitions(dashboard_browser_test PRIVATE
  WELLCLEAR_MONITOR_EXE="$<TARGET_FILE:wellclear-monitor>"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>"
  WELLCLEAR_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(dashboard_browser_test wellclear-monitor wellclear-agent wellclear-topic)
set_tests_properties(dashboard_browser_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=52"
  TIMEOUT 240)
