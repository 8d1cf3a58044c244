# wellclear-traffic + wellclear-tracker + wellclear-agent as real processes on
# the loopback configuration (issue 6), and the two services' configuration.
wellclear_add_test(surveillance_config_test SOURCES surveillance_config_test.cpp
  feed_formats_test.cpp
  LIBRARIES wellclear_traffic_app wellclear_tracker_app LABELS unit)
target_compile_definitions(surveillance_config_test PRIVATE
  WELLCLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

wellclear_add_process_test(surveillance_integration_test
  SOURCES surveillance_integration_test.cpp SOURCE_DIR LABELS integration
  SERVICES wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic wellclear-monitor
  DOMAIN 47 TIMEOUT 180)

# SBS-1 over TCP, captures, aircraft.json over HTTP into a real tracker (issue 7).
wellclear_add_process_test(feeds_integration_test SOURCES feeds_integration_test.cpp
  LIBRARIES wellclear::feeds wellclear::net wellclear::geo PkgConfig::HTTPLIB LABELS integration
  SERVICES wellclear-traffic wellclear-tracker DOMAIN 48 TIMEOUT 240)

# Our Mode S path (Beast, raw, SBS-1, aircraft.json readers, the decoder, the
# tracker) against Debian's dump1090-mutability fed with frames encoded from
# the specification (tests/feeds/mode_s_encoder.hpp); deploy/install-deps.sh
# installs it.
find_program(DUMP1090_EXE dump1090-mutability)
wellclear_add_process_test(dump1090_peer_test SOURCES dump1090_peer_test.cpp
  LIBRARIES wellclear::feeds wellclear::net wellclear::geo LABELS integration
  SERVICES wellclear-tracker DOMAIN 61 TIMEOUT 120
  DEFINITIONS WELLCLEAR_DUMP1090_EXE="${DUMP1090_EXE}")

# ASTERIX and Remote ID end to end (issue 21): wellclear-traffic's emitters
# into a tracker on those feeds only, an agent on the converging encounter.
wellclear_add_process_test(asterix_remote_id_integration_test
  SOURCES asterix_remote_id_integration_test.cpp SOURCE_DIR
  LIBRARIES wellclear::feeds wellclear::geo wellclear::net LABELS integration
  SERVICES wellclear-agent wellclear-traffic wellclear-tracker DOMAIN 62 TIMEOUT 240)
