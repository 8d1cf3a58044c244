wellclear_add_test(feeds_test SOURCES sbs_test.cpp aircraft_json_test.cpp feed_io_test.cpp
  beast_test.cpp mode_s_test.cpp gdl90_test.cpp asterix_test.cpp remote_id_test.cpp
  LIBRARIES wellclear::feeds LABELS unit)

# 12 s of libFuzzer on each of the seven feed decoders (clang, ASan+UBSan).
wellclear_add_fuzz_test(feeds_fuzz SECONDS 12 TIMEOUT 600)

# Field by field against Wireshark's ASTERIX dissector (tshark, a peer
# decoder that deploy/install-deps.sh installs); fails without tshark unless
# WELLCLEAR_ALLOW_MISSING_PEERS=1.
wellclear_add_test(asterix_tshark_test SOURCES asterix_tshark_test.cpp
  LIBRARIES wellclear::feeds nlohmann_json::nlohmann_json LABELS unit)
