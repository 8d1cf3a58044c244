wellclear_add_test(monitor_test SOURCES geometry_test.cpp pairs_test.cpp monitor_test.cpp
  LIBRARIES wellclear::monitor LABELS unit)
