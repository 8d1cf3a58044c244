# The service layer's shared pieces (issue 17 item 3). Two targets so the
# offline tools stay free of DDS:
#   wellclear::service_main  ServiceMain: flags, logger, config load, exit codes
#   wellclear::service       + the runtime (participant, waitset, signals,
#                            heartbeat, the one period policy)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

add_library(wellclear_service_main src/service_main.cpp src/schedule.cpp)
add_library(wellclear::service_main ALIAS wellclear_service_main)
target_include_directories(wellclear_service_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_service_main PUBLIC wellclear::core CLI11::CLI11 spdlog::spdlog)

add_library(wellclear_service src/runtime.cpp)
add_library(wellclear::service ALIAS wellclear_service)
target_link_libraries(wellclear_service PUBLIC wellclear::service_main wellclear::bus)
