add_library(wellclear_sim_app sim_app.cpp svg_plots.cpp batch_app.cpp gain_fit_app.cpp sim_cli.cpp)
target_include_directories(wellclear_sim_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wellclear_sim_app PUBLIC wellclear::sim wellclear::config nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(wellclear-sim main.cpp)
target_link_libraries(wellclear-sim PRIVATE wellclear_sim_app wellclear::service_main)
