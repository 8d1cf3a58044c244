# Process-level tests of the bus and wellclear-topic (DESIGN.md §3): real
# processes on the loopback configuration, each test binary on its own domain.
set(loopback_xml "${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

add_library(wellclear_integration_support STATIC subprocess.cpp ../bus/loopback_env.cpp)
target_compile_definitions(wellclear_integration_support PUBLIC WELLCLEAR_LOOPBACK_XML="${loopback_xml}")
target_link_libraries(wellclear_integration_support PUBLIC wellclear::bus)

find_package(CLI11 REQUIRED)

# One participant of the discovery test.
add_executable(bus_peer bus_peer.cpp)
target_link_libraries(bus_peer PRIVATE wellclear::bus CLI11::CLI11)

wellclear_add_process_test(topic_tool_integration_test SOURCES topic_tool_test.cpp
  LABELS integration SERVICES wellclear-topic DOMAIN 44 TIMEOUT 180)

wellclear_add_process_test(discovery_integration_test SOURCES discovery_test.cpp
  LABELS integration SERVICES wellclear-topic
  DEFINITIONS BUS_PEER_EXE="$<TARGET_FILE:bus_peer>" DOMAIN 45 TIMEOUT 120)
add_dependencies(discovery_integration_test bus_peer)

# Hosts that are really separate (issue 9): traffic + tracker, an agent and
# the monitor in three network namespaces on one bridge, DDS over
# deploy/cyclonedds/netns.xml; the agent's link goes down for 5 s. Needs root;
# the script creates and removes every namespace, bridge and veth it uses.
# Airspace sectors across four such hosts (issue 23): a tracker shard and a
# monitor shard per host, the converging encounter on their borders, one
# host's link down for 5 s during it.
foreach(it netns_integration_test:netns_test netns_sectors_test:netns_sectors_test)
  string(REPLACE ":" ";" parts ${it})
  list(GET parts 0 name)
  list(GET parts 1 script)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh
      --agent $<TARGET_FILE:wellclear-agent> --traffic $<TARGET_FILE:wellclear-traffic>
      --tracker $<TARGET_FILE:wellclear-tracker> --monitor $<TARGET_FILE:wellclear-monitor>
      --topic $<TARGET_FILE:wellclear-topic>
      --source-dir ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS netns TIMEOUT 120)
endforeach()

# The end-to-end latency's source stamp through traffic -> tracker -> agent
# (issue 11, item 5; the measurement itself is tests/perf/e2e_latency.sh).
wellclear_add_process_test(source_stamp_integration_test SOURCES source_stamp_test.cpp
  LABELS integration SERVICES wellclear-agent wellclear-traffic wellclear-tracker
  DOMAIN 60 TIMEOUT 60)
