# The docker compose demo (issues 9 and 27).
#
# compose_files_test: the checked-in compose files are what
# deploy/make-compose.sh makes of deploy/scenarios/demo.textproto with this
# build's wellclear-sim (no Docker needed).
add_test(NAME compose_files_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/make-compose.sh --check --sim $<TARGET_FILE:wellclear-sim>)
set_tests_properties(compose_files_test PROPERTIES LABELS deploy TIMEOUT 60)

# compose_test: tests/docker/compose_test.sh builds the image from this
# source tree and flies the demo with deploy/docker-compose.yml under a
# project name of its own. Needs root; it starts dockerd when it is not
# running. Serial: the image build takes every core.
add_test(NAME compose_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh)
set_tests_properties(compose_test PROPERTIES LABELS docker TIMEOUT 2400 RUN_SERIAL TRUE)
