wellclear_add_test(mavlink_test SOURCES mavlink_test.cpp LIBRARIES wellclear::mavlink LABELS unit)
