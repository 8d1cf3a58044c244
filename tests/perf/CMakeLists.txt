# Benchmarks are built with the tests but not registered with ctest: they are
# measurements, not pass/fail checks (run them from build/<preset>/bin).
find_package(benchmark REQUIRED)

add_executable(avoidance_bench avoidance_bench.cpp law_reference_call.cpp)
target_link_libraries(avoidance_bench PRIVATE wellclear::avoidance benchmark::benchmark)
target_include_directories(avoidance_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/avoidance)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE wellclear_sim_app benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(agent_bench agent_bench.cpp)
target_link_libraries(agent_bench PRIVATE wellclear::guidance wellclear::bus benchmark::benchmark)
target_compile_definitions(agent_bench PRIVATE
  WELLCLEAR_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

add_executable(tracking_bench tracking_bench.cpp)
target_link_libraries(tracking_bench PRIVATE wellclear::tracking wellclear::sim benchmark::benchmark)

add_executable(monitor_bench monitor_bench.cpp)
target_link_libraries(monitor_bench PRIVATE wellclear::monitor benchmark::benchmark)

# End-to-end latency and discovery probe of tests/perf/e2e_latency.sh and
# many_agents.sh (a subscriber of wellclear/vehicle_state and wellclear/status).
find_package(CLI11 REQUIRED)
add_executable(e2e_probe e2e_probe.cpp)
target_link_libraries(e2e_probe PRIVATE wellclear::bus CLI11::CLI11)

add_executable(mavlink_bench mavlink_bench.cpp)
target_link_libraries(mavlink_bench PRIVATE wellclear::mavlink benchmark::benchmark)

# The receiver feeds' decoders: Beast + Mode S against SBS-1 lines.
add_executable(feeds_bench feeds_bench.cpp)
target_link_libraries(feeds_bench PRIVATE wellclear::feeds benchmark::benchmark)

# A model by simulation of the per-agent receive rate in a city's airspace,
# with and without sectors (issue 23; BENCHMARKS.md).
add_executable(sector_model sector_model.cpp)
target_link_libraries(sector_model PRIVATE wellclear::core CLI11::CLI11)

# The monitor's alert history: a one-hour window of 1,000,000 events (issue 25).
add_executable(history_bench history_bench.cpp)
target_link_libraries(history_bench PRIVATE wellclear_monitor_app benchmark::benchmark)

# Recordings (issue 25): open, seek and a full scan of a synthetic one-hour file.
add_executable(record_bench record_bench.cpp)
target_link_libraries(record_bench PRIVATE wellclear::record benchmark::benchmark)
