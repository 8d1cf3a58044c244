wellclear_add_test(record_test SOURCES convert_test.cpp log_file_test.cpp sample_messages.cpp
  LIBRARIES wellclear::record LABELS unit)
