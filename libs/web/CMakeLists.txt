# A small HTTP server for dashboards (issue 17 item 6): static assets, JSON
# and text documents, Server-Sent Event streams, JSON 404s; cpp-httplib on
# its own threads. Knows nothing of what it serves.
add_library(wellclear_web src/http_server.cpp)
add_library(wellclear::web ALIAS wellclear_web)
target_include_directories(wellclear_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wellclear_web PUBLIC wellclear::core spdlog::spdlog
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
