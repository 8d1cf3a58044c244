# MAVLink 2 codec (frames, the messages the autopilot backend uses, a
# stream parser). Pure: no I/O, no clocks, no threads; depends on nothing.
add_library(wellclear_mavlink src/parser.cpp)
add_library(wellclear::mavlink ALIAS wellclear_mavlink)
target_include_directories(wellclear_mavlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
