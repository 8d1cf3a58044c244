# Recordings (issue 8): the domain messages as the Protobuf messages of
# idl/proto/wellclear/record.proto, and the log file reader and writer. No DDS
# calls: the conversion walks the bus's field tables (wellclear/bus/fields.hpp),
# which name the IDL sample members too, hence the link to wellclear::bus.
# Format version 2 compresses its chunks with zstd (log_file.hpp).
add_library(wellclear_record src/entry.cpp src/convert.cpp src/log_file.cpp)
add_library(wellclear::record ALIAS wellclear_record)
target_include_directories(wellclear_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_record PUBLIC wellclear::core wellclear::proto PRIVATE wellclear::bus
  PkgConfig::ZSTD)
