# Surveillance feeds: the formats (SBS-1 BaseStation text, aircraft.json,
# captures, Beast binary and AVR raw frames, the Mode S / ADS-B decoder,
# GDL 90, ASTERIX CAT048/CAT034/CAT021/CAT062 both ways, Remote ID both
# ways) as pure parsing, encoding and combining; their
# transports are libs/net.
# No threads and no clocks here: the services own those.
add_library(wellclear_feeds src/sbs.cpp src/aircraft_json.cpp src/capture.cpp src/beast.cpp
  src/mode_s.cpp src/gdl90.cpp src/asterix.cpp src/asterix_cat021.cpp src/asterix_cat062.cpp
  src/asterix_encode.cpp src/remote_id.cpp)
add_library(wellclear::feeds ALIAS wellclear_feeds)
target_include_directories(wellclear_feeds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_feeds PUBLIC wellclear::core PRIVATE nlohmann_json::nlohmann_json)
