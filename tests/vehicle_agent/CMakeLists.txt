wellclear_add_test(agent_test SOURCES backend_test.cpp agent_config_test.cpp
  LIBRARIES wellclear_agent_app LABELS unit)
target_compile_definitions(agent_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real wellclear-agent processes on the loopback configuration.
wellclear_add_test(agent_integration_test SOURCES agent_integration_test.cpp
  LIBRARIES wellclear_integration_support wellclear::config wellclear::sim LABELS integration)
target_compile_definitions(agent_integration_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>")
add_dependencies(agent_integration_test wellclear-agent wellclear-topic)
set_tests_properties(agent_integration_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=46"
  TIMEOUT 400)
