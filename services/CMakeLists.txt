add_subdirectory(sim)
add_subdirectory(topic_tool)
