wellclear_add_test(feeds_test SOURCES sbs_test.cpp aircraft_json_test.cpp feed_io_test.cpp
  beast_test.cpp mode_s_test.cpp gdl90_test.cpp asterix_test.cpp LIBRARIES wellclear::feeds LABELS unit)

# 20 s of libFuzzer on each of the six feed parsers (clang, ASan+UBSan).
wellclear_add_fuzz_test(feeds_fuzz SECONDS 20 TIMEOUT 600)
