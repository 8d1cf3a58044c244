# The dashboard in headless Chromium against a real demo (issue 8): real
# processes on the loopback configuration, on this test's own domain.
wellclear_add_process_test(dashboard_browser_test SOURCES dashboard_test.cpp
  LIBRARIES PkgConfig::HTTPLIB nlohmann_json::nlohmann_json LABELS browser
  SERVICES wellclear-monitor wellclear-agent wellclear-topic
  DEFINITIONS WELLCLEAR_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  DOMAIN 52 TIMEOUT 240)

# The map (issue 25): label placement, clusters, pan/zoom and the cursor's
# latitude/longitude, the details panel, the title, tiles from a local server.
wellclear_add_process_test(dashboard_map_browser_test SOURCES map_test.cpp
  LIBRARIES PkgConfig::HTTPLIB nlohmann_json::nlohmann_json wellclear::geo LABELS browser
  SERVICES wellclear-monitor wellclear-topic
  DEFINITIONS WELLCLEAR_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  DOMAIN 56 TIMEOUT 240)

# The operator's console (issue 25): the history panel and an acknowledgement
# from the page, the page on its event stream, the replay seeked from the page
# against wellclear-replay --print.
wellclear_add_process_test(console_browser_test SOURCES console_test.cpp SOURCE_DIR
  LIBRARIES PkgConfig::HTTPLIB nlohmann_json::nlohmann_json wellclear::bus LABELS browser
  SERVICES wellclear-monitor wellclear-record wellclear-replay wellclear-topic
  DEFINITIONS WELLCLEAR_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  DOMAIN 72 TIMEOUT 240)
