set(loopback_xml "${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

wellclear_add_test(service_test
  SOURCES service_main_test.cpp schedule_test.cpp runtime_test.cpp ../bus/loopback_env.cpp
  LIBRARIES wellclear::service LABELS unit)
target_include_directories(service_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/bus)
target_compile_definitions(service_test PRIVATE WELLCLEAR_LOOPBACK_XML="${loopback_xml}")
set_tests_properties(service_test PROPERTIES
  ENVIRONMENT "CYCLONEDDS_URI=file://${loopback_xml};WELLCLEAR_TEST_DOMAIN=71"
  TIMEOUT 120)
