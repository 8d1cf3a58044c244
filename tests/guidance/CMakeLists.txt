wellclear_add_test(guidance_test SOURCES agent_core_test.cpp step_test.cpp
  LIBRARIES wellclear::guidance LABELS unit)
