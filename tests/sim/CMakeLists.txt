wellclear_add_test(sim_test SOURCES sim_test.cpp traffic_world_test.cpp LIBRARIES wellclear::sim LABELS unit)

# The paper's outcomes and the golden summaries run the shipped scenario files.
wellclear_add_test(sim_paper_test SOURCES paper_test.cpp golden_test.cpp vertical_test.cpp
  LIBRARIES wellclear::sim wellclear::config wellclear_sim_app LABELS sim)
target_compile_definitions(sim_paper_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

wellclear_add_test(sim_cli_test SOURCES cli_test.cpp LIBRARIES nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(sim_cli_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WELLCLEAR_SIM_EXE="$<TARGET_FILE:wellclear-sim>")
add_dependencies(sim_cli_test wellclear-sim)

# The grid neighbour search against brute force, snapshot by snapshot.
wellclear_add_test(sim_neighbour_search_test SOURCES neighbour_search_test.cpp
  sectored_view_test.cpp LIBRARIES wellclear_sim_app LABELS unit)
target_compile_definitions(sim_neighbour_search_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Monte Carlo assessment (wellclear-sim batch): the library, then the CLI.
wellclear_add_test(sim_batch_test SOURCES batch_test.cpp LIBRARIES wellclear::sim LABELS sim)
wellclear_add_test(sim_batch_cli_test SOURCES batch_cli_test.cpp
  LIBRARIES wellclear_integration_support nlohmann_json::nlohmann_json LABELS sim)
target_compile_definitions(sim_batch_cli_test PRIVATE WELLCLEAR_SIM_EXE="$<TARGET_FILE:wellclear-sim>")
add_dependencies(sim_batch_cli_test wellclear-sim)
