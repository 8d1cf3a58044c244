# Benchmarks are built with the tests but not registered with ctest: they are
# measurements, not pass/fail checks (run them from build/<preset>/bin).
find_package(benchmark REQUIRED)

add_executable(avoidance_bench avoidance_bench.cpp)
target_link_libraries(avoidance_bench PRIVATE wellclear::avoidance benchmark::benchmark)
