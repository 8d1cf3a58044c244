# Surveillance feed formats (SBS-1 BaseStation text, ...): pure parsing and
# combining; sockets live in the services.
add_library(wellclear_feeds src/sbs.cpp src/aircraft_json.cpp)
add_library(wellclear::feeds ALIAS wellclear_feeds)
target_include_directories(wellclear_feeds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_feeds PUBLIC wellclear::core PRIVATE nlohmann_json::nlohmann_json)
