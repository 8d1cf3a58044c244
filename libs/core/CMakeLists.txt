add_library(wellclear_core src/time.cpp src/checks.cpp src/sectors.cpp src/worker_pool.cpp)
find_package(Threads REQUIRED)  # WorkerPool
add_library(wellclear::core ALIAS wellclear_core)
target_include_directories(wellclear_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_features(wellclear_core PUBLIC cxx_std_20)
