wellclear_add_test(feeds_test SOURCES sbs_test.cpp aircraft_json_test.cpp feed_io_test.cpp
  LIBRARIES wellclear::feeds LABELS unit)

# 60 s of libFuzzer on the SBS-1 and aircraft.json parsers (clang, ASan+UBSan).
find_program(CLANGXX clang++)
if(CLANGXX)
  add_test(NAME feeds_fuzz COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh ${CMAKE_CURRENT_BINARY_DIR}/fuzz 30)
  set_tests_properties(feeds_fuzz PROPERTIES LABELS fuzz TIMEOUT 300
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
