wellclear_add_test(record_test SOURCES convert_test.cpp log_file_test.cpp sample_messages.cpp
  LIBRARIES wellclear::record LABELS unit)

# wellclear-replay --info on files the test writes (no DDS).
wellclear_add_test(replay_info_test SOURCES replay_info_test.cpp sample_messages.cpp
  LIBRARIES wellclear_recorder_app wellclear::record LABELS unit)

# Real wellclear-record / wellclear-replay processes on the loopback
# configuration, fed by wellclear-agent and wellclear-topic; the replay of a
# forced conflict into wellclear-monitor.
wellclear_add_test(record_replay_integration_test SOURCES record_replay_integration_test.cpp
  LIBRARIES wellclear_integration_support wellclear::record LABELS integration)
target_compile_definitions(record_replay_integration_test PRIVATE
  WELLCLEAR_RECORD_EXE="$<TARGET_FILE:wellclear-record>"
  WELLCLEAR_REPLAY_EXE="$<TARGET_FILE:wellclear-replay>"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>"
  WELLCLEAR_MONITOR_EXE="$<TARGET_FILE:wellclear-monitor>"
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(record_replay_integration_test
  wellclear-record wellclear-replay wellclear-agent wellclear-topic wellclear-monitor)
set_tests_properties(record_replay_integration_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=53"
  TIMEOUT 180)
