# Pure maths of DESIGN.md §4: no DDS, Protobuf, logging or clocks.
add_library(wellclear_avoidance src/law.cpp src/combine.cpp src/vehicle_model.cpp src/traditional.cpp
  src/gain_fit.cpp src/velocity_obstacle.cpp)
add_library(wellclear::avoidance ALIAS wellclear_avoidance)
target_include_directories(wellclear_avoidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_avoidance PUBLIC wellclear::core)
