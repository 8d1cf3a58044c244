# The generated reference pages (docs/reference/generate.py):
#
#   cmake --build build/ci --target docs_reference
#
# rewrites docs/reference/{config,topics,cli,README}.md in the source tree
# from the .proto files, the IDL, libs/bus and the --help of this build's
# wellclear-* executables. Not part of ALL; tests/docs checks that the
# committed pages are what it makes (docs_reference_test).

# Debian's python3 first: python3-protobuf is installed for it (another
# python3 earlier on PATH, e.g. a pyenv one, lacks it).
find_program(WELLCLEAR_DOCS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(WELLCLEAR_DOCS_PYTHON NAMES python3)

# Every executable target named wellclear-* under services/.
function(wellclear_collect_executables dir out)
  set(found)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE" AND target MATCHES "^wellclear-")
      list(APPEND found ${target})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    wellclear_collect_executables(${subdir} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
wellclear_collect_executables(${PROJECT_SOURCE_DIR}/services WELLCLEAR_EXECUTABLES)
list(GET WELLCLEAR_EXECUTABLES 0 first_executable)

add_custom_target(docs_reference
  COMMAND ${WELLCLEAR_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reference/generate.py
    --bin-dir $<TARGET_FILE_DIR:${first_executable}>
    --out ${CMAKE_CURRENT_SOURCE_DIR}/reference
    --protoc $<TARGET_FILE:protobuf::protoc>
  COMMENT "Regenerating docs/reference from the sources and the wellclear-* executables"
  VERBATIM)
add_dependencies(docs_reference ${WELLCLEAR_EXECUTABLES})
