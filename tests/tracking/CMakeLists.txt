wellclear_add_test(tracking_test
  SOURCES kalman_test.cpp gating_test.cpp assignment_test.cpp tracker_test.cpp
    cooperative_test.cpp ospa_test.cpp
  LIBRARIES wellclear::tracking LABELS unit)
