# The docker compose deployment (issue 9): tests/docker/compose_test.sh builds
# the image from this source tree and runs deploy/docker-compose.yml under a
# project name of its own. Needs root; it starts dockerd when it is not
# running. Serial: the image build takes every core.
add_test(NAME compose_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh)
set_tests_properties(compose_test PROPERTIES LABELS docker TIMEOUT 1800 RUN_SERIAL TRUE)
