# The documentation's checks (tests/docs/README.md), plain Python scripts.
# Label docs: they read the source tree's Markdown and run the built
# executables, so tests/run.sh runs them with the ci preset only.
set(docs_python ${WELLCLEAR_DOCS_PYTHON})
set(bin_dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})

# docs/reference/ is what docs/reference/generate.py makes of this build.
add_test(NAME docs_reference_test
  COMMAND ${docs_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py
    --bin-dir ${bin_dir} --protoc $<TARGET_FILE:protobuf::protoc> --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_reference_test PROPERTIES LABELS docs TIMEOUT 120)

# Every relative link and anchor of README.md, BENCHMARKS.md and docs/**/*.md
# resolves (after the checker's self-test on fixtures/links).
add_test(NAME docs_links_test
  COMMAND ${docs_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py
    --self-test --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links_test PROPERTIES LABELS docs TIMEOUT 60)

# The <!-- doc-test --> shell blocks run as written against this build
# (after the runner's self-test on fixtures/commands).
add_test(NAME docs_commands_test
  COMMAND ${docs_python} ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py
    --self-test --build-dir ${CMAKE_BINARY_DIR} --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_commands_test PROPERTIES LABELS docs TIMEOUT 900
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
