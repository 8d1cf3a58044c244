# Faults survived (issue 10): real processes killed, a lossy network, a feed
# that dies, bad input on every edge. Label `faults`, in the default run; one
# binary per group so that ctest runs them in parallel, each on its own
# domain. The lossy one runs every process on loopback-lossy.xml (set by the
# test itself: the support library forces loopback.xml before main).
foreach(group kill:56 lossy:57 input:58)
  string(REPLACE ":" ";" parts ${group})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  wellclear_add_process_test(faults_${name}_test SOURCES ${name}_test.cpp SOURCE_DIR
    LIBRARIES wellclear::feeds wellclear::net PkgConfig::HTTPLIB LABELS faults
    SERVICES wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic
    DOMAIN ${domain} TIMEOUT 240)
endforeach()
target_compile_definitions(faults_lossy_test PRIVATE
  WELLCLEAR_LOSSY_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback-lossy.xml")
