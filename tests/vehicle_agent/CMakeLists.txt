wellclear_add_test(agent_test SOURCES backend_test.cpp agent_config_test.cpp autopilot_session_test.cpp
  LIBRARIES wellclear_agent_app LABELS unit)
target_compile_definitions(agent_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real wellclear-agent processes on the loopback configuration.
wellclear_add_process_test(agent_integration_test SOURCES agent_integration_test.cpp SOURCE_DIR
  LIBRARIES wellclear::config wellclear::sim LABELS integration
  SERVICES wellclear-agent wellclear-topic DOMAIN 46 TIMEOUT 400)
