wellclear_add_test(feeds_test SOURCES sbs_test.cpp LIBRARIES wellclear::feeds LABELS unit)
