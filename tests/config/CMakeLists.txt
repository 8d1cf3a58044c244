wellclear_add_test(config_test SOURCES scenario_file_test.cpp LIBRARIES wellclear::config LABELS unit)
target_compile_definitions(config_test PRIVATE WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
