add_subdirectory(sim)
add_subdirectory(topic_tool)
add_subdirectory(vehicle_agent)
