# Protobuf messages of configuration and scenario files (text format).
add_library(wellclear_proto STATIC wellclear/scenario.proto wellclear/agent.proto
  wellclear/traffic.proto wellclear/tracker.proto)
add_library(wellclear::proto ALIAS wellclear_proto)
target_sources(wellclear_proto PRIVATE wellclear/record.proto)  # recordings, libs/record
target_sources(wellclear_proto PRIVATE wellclear/monitor.proto)  # wellclear-monitor
protobuf_generate(TARGET wellclear_proto
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(wellclear_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(wellclear_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(wellclear_proto PRIVATE -w)
