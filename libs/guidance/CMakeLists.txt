# The one per-vehicle guidance step (DESIGN.md §5) and the agent's decisions
# around it: pure, no DDS, Protobuf, logging or clocks.
add_library(wellclear_guidance src/world.cpp src/step.cpp src/agent_core.cpp)
add_library(wellclear::guidance ALIAS wellclear_guidance)
target_include_directories(wellclear_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_guidance PUBLIC wellclear::avoidance wellclear::core)
