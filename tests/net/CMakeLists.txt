wellclear_add_test(net_test SOURCES net_test.cpp LIBRARIES wellclear::net LABELS unit)
