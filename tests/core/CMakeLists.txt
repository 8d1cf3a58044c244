wellclear_add_test(core_test
  SOURCES result_test.cpp time_test.cpp point_grid_test.cpp worker_pool_test.cpp checks_test.cpp sectors_test.cpp
  LIBRARIES wellclear::core LABELS unit)
