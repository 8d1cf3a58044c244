cmake_minimum_required(VERSION 3.25)
project(wellclear VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable of a build lands in <build>/bin (the presets pass this too;
# the default keeps a plain `cmake -B` build the same shape).
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endif()

option(WELLCLEAR_BUILD_TESTS "Build the test binaries" ON)
option(WELLCLEAR_BUILD_BENCHMARKS "Build the Google Benchmark binaries under tests/perf" ON)

# Every dependency is a Debian package (DESIGN.md §6), found once here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
# cpp-httplib ships a pkg-config file only (Debian libcpp-httplib-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The monitor's alert history (SQLite) and the recordings' compressed chunks (zstd).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_subdirectory(idl/proto)
add_subdirectory(libs)
add_subdirectory(services)
# docs/: the reference pages' generator (a developer target); not in the
# Docker build context, which holds only what the executables are built from.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/docs/CMakeLists.txt)
  add_subdirectory(docs)
endif()

if(WELLCLEAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
