# README.md and docs/: the README stays a short front door, every relative link and anchor
# resolves, and no page points outside the repository for the rules. Reads files only: well
# under a second, so the sanitized pass runs it too.
find_program(SVC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SVC_SYSTEM_PYTHON)
  add_test(NAME "docs: README and docs/ pages"
           COMMAND ${SVC_SYSTEM_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${PROJECT_SOURCE_DIR})
endif()
