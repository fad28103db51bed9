# docker/ cannot be built here by CI (no Docker engine; scripts/container-check.sh builds and
# runs the images with buildah): check what can be checked. The image is built plain: a
# sanitized build's programs need the sanitizer runtimes too.
if(SVC_SANITIZE)
  return()
endif()
find_program(SVC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SVC_SYSTEM_PYTHON AND TARGET svc-server AND TARGET svc-agent)
  add_test(NAME "docker: files and runtime packages"
           COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_docker.py ${CMAKE_BINARY_DIR})
  add_test(NAME "docker: compose.yaml"
           COMMAND ${SVC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compose.py ${CMAKE_BINARY_DIR})
endif()
