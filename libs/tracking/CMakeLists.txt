# Multi-target tracking (DESIGN.md §1, wellclear-tracker): pure maths, no DDS,
# Protobuf, logging or clocks; time comes in as stamps.
add_library(wellclear_tracking src/kalman.cpp src/gating.cpp src/assignment.cpp
  src/cooperative.cpp src/ospa.cpp src/tracker.cpp src/system_tracks.cpp src/vertical_filter.cpp
  src/shard.cpp)
add_library(wellclear::tracking ALIAS wellclear_tracking)
target_include_directories(wellclear_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_tracking PUBLIC wellclear::core)
