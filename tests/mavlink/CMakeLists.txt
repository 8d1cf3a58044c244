wellclear_add_test(mavlink_test SOURCES mavlink_test.cpp LIBRARIES wellclear::mavlink LABELS unit)

# Against npm's node-mavlink (pinned in peer/package-lock.json), run with the
# machine's node: the fixture mavlink_peer_setup installs it into
# <build>/mavlink-peer first (skipped when already there).
find_program(NODE_EXE node)
find_package(nlohmann_json REQUIRED)
wellclear_add_test(mavlink_peer_test SOURCES mavlink_peer_test.cpp
  LIBRARIES wellclear::mavlink nlohmann_json::nlohmann_json LABELS unit)
target_compile_definitions(mavlink_peer_test PRIVATE
  WELLCLEAR_NODE_EXE="${NODE_EXE}"
  WELLCLEAR_PEER_JS="${CMAKE_CURRENT_SOURCE_DIR}/peer/peer.js"
  WELLCLEAR_PEER_DIR="${PROJECT_BINARY_DIR}/mavlink-peer")
add_test(NAME mavlink_peer_setup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peer/setup.sh ${PROJECT_BINARY_DIR})
set_tests_properties(mavlink_peer_setup PROPERTIES LABELS unit FIXTURES_SETUP mavlink_peer TIMEOUT 300)
set_tests_properties(mavlink_peer_test PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 60)

# 30 s of libFuzzer on the stream parser (clang, ASan+UBSan), seeds from the codec.
wellclear_add_fuzz_test(mavlink_fuzz)
