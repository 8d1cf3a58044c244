# The offline scenario runner: pure, deterministic, no DDS, Protobuf or clocks.
add_library(wellclear_sim src/scenario.cpp src/obstacle_motion.cpp src/traffic_world.cpp src/simulator.cpp src/radar.cpp
  src/encounter.cpp src/batch.cpp src/statistics.cpp src/tracked_sensor.cpp)
add_library(wellclear::sim ALIAS wellclear_sim)
target_include_directories(wellclear_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)  # the batch runs encounters on std::threads
# wellclear::tracking (the tracked sensor's tracker) is pure too: it links only wellclear::core.
target_link_libraries(wellclear_sim PUBLIC wellclear::guidance wellclear::avoidance wellclear::tracking
  PRIVATE Threads::Threads)
