wellclear_add_test(agent_test SOURCES backend_test.cpp agent_config_test.cpp autopilot_session_test.cpp
  mavlink_backend_test.cpp
  LIBRARIES wellclear_agent_app LABELS unit)
target_compile_definitions(agent_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real wellclear-agent processes on the loopback configuration.
wellclear_add_process_test(agent_integration_test SOURCES agent_integration_test.cpp SOURCE_DIR
  LIBRARIES wellclear::config wellclear::sim LABELS integration
  SERVICES wellclear-agent wellclear-topic DOMAIN 46 TIMEOUT 400)

# AutopilotSession over UDP against a fake PX4 on npm's node-mavlink
# (tests/mavlink/fake_autopilot.js), installed by the mavlink_peer_setup fixture.
find_program(NODE_EXE node)
find_package(nlohmann_json REQUIRED)
wellclear_add_test(autopilot_link_test SOURCES autopilot_link_test.cpp
  LIBRARIES wellclear_agent_app wellclear::net wellclear_integration_support
    nlohmann_json::nlohmann_json
  LABELS integration)
target_include_directories(autopilot_link_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(autopilot_link_test PRIVATE
  WELLCLEAR_NODE_EXE="${NODE_EXE}"
  WELLCLEAR_FAKE_AUTOPILOT_JS="${PROJECT_SOURCE_DIR}/tests/mavlink/fake_autopilot.js"
  WELLCLEAR_PEER_DIR="${PROJECT_BINARY_DIR}/mavlink-peer")
set_tests_properties(autopilot_link_test PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 180)

# wellclear-agent with backend MAVLINK as a real process against the fake
# autopilot (PX4 over UDP, ArduPilot over TCP), with wellclear-traffic and
# wellclear-tracker over DDS.
wellclear_add_process_test(mavlink_agent_test SOURCES mavlink_agent_test.cpp SOURCE_DIR
  LIBRARIES wellclear::net wellclear::mavlink nlohmann_json::nlohmann_json LABELS integration
  SERVICES wellclear-agent wellclear-traffic wellclear-tracker wellclear-sim DOMAIN 49 TIMEOUT 300
  DEFINITIONS WELLCLEAR_NODE_EXE="${NODE_EXE}"
    WELLCLEAR_FAKE_AUTOPILOT_JS="${PROJECT_SOURCE_DIR}/tests/mavlink/fake_autopilot.js"
    WELLCLEAR_PEER_DIR="${PROJECT_BINARY_DIR}/mavlink-peer")
set_tests_properties(mavlink_agent_test PROPERTIES FIXTURES_REQUIRED mavlink_peer)
