wellclear_add_test(geo_test SOURCES geo_test.cpp LIBRARIES wellclear::geo LABELS unit)
