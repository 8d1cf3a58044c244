# Conflict detection of wellclear-monitor (DESIGN.md §1): pure maths, no DDS,
# Protobuf, logging or clocks; time comes in as stamps.
add_library(wellclear_monitor src/geometry.cpp src/pairs.cpp src/well_clear.cpp src/monitor.cpp
  src/shard.cpp)
add_library(wellclear::monitor ALIAS wellclear_monitor)
target_include_directories(wellclear_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_monitor PUBLIC wellclear::core PRIVATE wellclear::avoidance)
