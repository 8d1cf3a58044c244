# DDS Security (issue 10): the demo PKI and its same-CA check
# (deploy/security/*.sh), and real services with security on against three
# attackers. Label security; domains 54 and 55.
add_test(NAME security_pki_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pki_test.sh
  --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(security_pki_test PROPERTIES LABELS security TIMEOUT 180)

wellclear_add_process_test(security_integration_test SOURCES security_integration_test.cpp
  SOURCE_DIR LIBRARIES PkgConfig::HTTPLIB LABELS security
  SERVICES wellclear-monitor wellclear-agent wellclear-traffic wellclear-tracker wellclear-topic
  DOMAIN 54 TIMEOUT 240)
