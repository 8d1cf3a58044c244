wellclear_add_test(feeds_test SOURCES sbs_test.cpp aircraft_json_test.cpp feed_io_test.cpp
  LIBRARIES wellclear::feeds LABELS unit)

# 60 s of libFuzzer on the SBS-1 and aircraft.json parsers (clang, ASan+UBSan).
wellclear_add_fuzz_test(feeds_fuzz)
