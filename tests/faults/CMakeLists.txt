# Faults survived (issue 10): real processes killed, a lossy network, a feed
# that dies, bad input on every edge. Label `faults`, in the default run; one
# binary per group so that ctest runs them in parallel, each on its own
# domain. The lossy one runs every process on loopback-lossy.xml (set by the
# test itself: the support library forces loopback.xml before main).
set(faults_exes
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WELLCLEAR_MONITOR_EXE="$<TARGET_FILE:wellclear-monitor>"
  WELLCLEAR_AGENT_EXE="$<TARGET_FILE:wellclear-agent>"
  WELLCLEAR_TRAFFIC_EXE="$<TARGET_FILE:wellclear-traffic>"
  WELLCLEAR_TRACKER_EXE="$<TARGET_FILE:wellclear-tracker>"
  WELLCLEAR_TOPIC_EXE="$<TARGET_FILE:wellclear-topic>")
foreach(group kill:56 lossy:57 input:58)
  string(REPLACE ":" ";" parts ${group})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  wellclear_add_test(faults_${name}_test SOURCES ${name}_test.cpp
    LIBRARIES wellclear_integration_support wellclear::feeds PkgConfig::HTTPLIB LABELS faults)
  target_compile_definitions(faults_${name}_test PRIVATE ${faults_exes})
  add_dependencies(faults_${name}_test
    wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic)
  set_tests_properties(faults_${name}_test PROPERTIES
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;WELLCLEAR_TEST_DOMAIN=${domain}"
    TIMEOUT 240)
endforeach()
target_compile_definitions(faults_lossy_test PRIVATE
  WELLCLEAR_LOSSY_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback-lossy.xml")
