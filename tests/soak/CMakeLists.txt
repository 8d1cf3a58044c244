# The soak (tests/soak/soak.sh): the demo for 10 minutes with its verdicts.
# Label soak; tests/run.sh leaves it out of the default run (tests/run.sh -L soak).
# It builds and runs the release preset through deploy/demo.sh.
add_test(NAME soak_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh --minutes 10
  --run-dir ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(soak_test PROPERTIES LABELS soak TIMEOUT 3600)
