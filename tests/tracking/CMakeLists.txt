wellclear_add_test(tracking_test
  SOURCES kalman_test.cpp gating_test.cpp assignment_test.cpp tracker_test.cpp
    cooperative_test.cpp ospa_test.cpp radar_test.cpp system_tracks_test.cpp vertical_filter_test.cpp
    shard_test.cpp
  LIBRARIES wellclear::tracking wellclear::sim LABELS unit)

# Two targets crossing under a simulated radar, 300 s in process (no DDS).
wellclear_add_test(tracking_accuracy_test SOURCES accuracy_test.cpp
  LIBRARIES wellclear::tracking wellclear::sim LABELS tracking)

# The demo scenario with a radar that also sees the vehicles (no DDS).
wellclear_add_test(tracking_echo_test SOURCES echo_test.cpp
  LIBRARIES wellclear::tracking wellclear::sim wellclear::config LABELS tracking)
target_compile_definitions(tracking_echo_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
