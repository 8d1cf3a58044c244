# The offline scenario runner: pure, deterministic, no DDS, Protobuf or clocks.
add_library(wellclear_sim src/scenario.cpp src/obstacle_motion.cpp src/traffic_world.cpp src/simulator.cpp src/radar.cpp
  src/encounter.cpp src/batch.cpp src/statistics.cpp)
add_library(wellclear::sim ALIAS wellclear_sim)
target_include_directories(wellclear_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)  # the batch runs encounters on std::threads
target_link_libraries(wellclear_sim PUBLIC wellclear::guidance wellclear::avoidance PRIVATE Threads::Threads)
