# The DDS layer (DESIGN.md §3): the IDL types, and a thin RAII wrapper over the
# Cyclone DDS C API with the QoS, conversions and boundary validation.
find_package(CycloneDDS 0.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# idl/wellclear.idl compiled by idlc, the generated C built once into one
# static library (idlc_generate's own target is an INTERFACE library that
# would compile the C again into every consumer).
idlc_generate(TARGET wellclear_idl_generated FILES "${PROJECT_SOURCE_DIR}/idl/wellclear.idl")
add_library(wellclear_idl STATIC)
add_library(wellclear::idl ALIAS wellclear_idl)
target_link_libraries(wellclear_idl PRIVATE wellclear_idl_generated PUBLIC CycloneDDS::ddsc)
# SYSTEM: warnings and clang-tidy findings in generated code are not ours.
target_include_directories(wellclear_idl SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

add_library(wellclear_bus
  src/error.cpp src/participant.cpp src/qos.cpp src/validation.cpp src/waitset.cpp
  src/status.cpp src/json.cpp src/domain.cpp)
add_library(wellclear::bus ALIAS wellclear_bus)
target_include_directories(wellclear_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_bus
  PUBLIC wellclear::core wellclear::idl nlohmann_json::nlohmann_json spdlog::spdlog
  # domain.hpp maps their plot and track types to the wire messages
         wellclear::sim wellclear::tracking)
