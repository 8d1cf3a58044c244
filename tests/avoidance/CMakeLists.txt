wellclear_add_test(avoidance_test
  SOURCES functions_test.cpp law_test.cpp command_test.cpp combine_test.cpp vehicle_model_test.cpp
    traditional_test.cpp gain_fit_test.cpp velocity_obstacle_test.cpp
  LIBRARIES wellclear::avoidance LABELS unit)

# The fused command loop against the law as it was (law_reference.hpp).
wellclear_add_test(avoidance_law_speed_test SOURCES law_speed_test.cpp
  LIBRARIES wellclear::avoidance LABELS unit)

# The law's extensions beyond the paper (docs/safety.md).
wellclear_add_test(avoidance_extensions_test SOURCES extensions_test.cpp
  LIBRARIES wellclear::avoidance LABELS unit)
