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
# The Monte Carlo's tracked sensor (radar plots through libs/tracking's tracker).
wellclear_add_test(sim_tracked_sensor_test SOURCES tracked_sensor_test.cpp LIBRARIES wellclear::sim
  LABELS sim)
wellclear_add_test(sim_batch_cli_test SOURCES batch_cli_test.cpp
  LIBRARIES wellclear_integration_support nlohmann_json::nlohmann_json LABELS sim)
target_compile_definitions(sim_batch_cli_test PRIVATE WELLCLEAR_SIM_EXE="$<TARGET_FILE:wellclear-sim>")
add_dependencies(sim_batch_cli_test wellclear-sim)
# Safety beyond the paper (docs/safety.md): the overtaking scenario, the
# extended law, the margins, the tracked sensor and the VO in the batch.
wellclear_add_test(sim_safety_test SOURCES safety_test.cpp
  LIBRARIES wellclear::sim wellclear::config LABELS sim)
target_compile_definitions(sim_safety_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue 22: the pre-altitude scenarios' summaries byte for byte against their
# goldens; a scenario obstacle's kind through the radar to Track.category; a
# vehicle that sends no altitude is at every altitude for the monitor.
wellclear_add_test(sim_summary_bytes_test SOURCES summary_bytes_test.cpp LABELS sim)
target_compile_definitions(sim_summary_bytes_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WELLCLEAR_SIM_EXE="$<TARGET_FILE:wellclear-sim>")
add_dependencies(sim_summary_bytes_test wellclear-sim)
wellclear_add_test(sim_altitude_contract_test SOURCES radar_category_test.cpp
  unknown_altitude_test.cpp
  LIBRARIES wellclear::sim wellclear::tracking wellclear::bus wellclear::monitor LABELS unit)
