# The Python client's tests: unittest modules run by Debian's /usr/bin/python3 (the Python
# that has python3-zmq, python3-protobuf and python3-numpy; a pyenv python3 earlier on PATH
# would not). Each module that needs a server starts a real svc-server on a free loopback
# port and stops it after.
find_program(SVC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SVC_SYSTEM_PYTHON)
  message(STATUS "tests/python: /usr/bin/python3 not found, Python client tests skipped")
  return()
endif()
if(NOT TARGET svc_client_python)
  message(STATUS "tests/python: the Python client is not built (SVC_BUILD_CLIENT=OFF), skipped")
  return()
endif()

set(SVC_PY_TEST_ENV
  "PYTHONPATH=${SVC_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "SVC_PYTHON_DIR=${SVC_PYTHON_DIR}"
  "SVC_RANDOM_AGENT=${SVC_RANDOM_AGENT_PY}")

function(svc_python_test module)
  add_test(NAME python.${module}
    COMMAND ${SVC_SYSTEM_PYTHON} -B -m unittest -v ${module}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(env ${SVC_PY_TEST_ENV} ${ARGN})
  set_tests_properties(python.${module} PROPERTIES
    ENVIRONMENT "${env}"
    LABELS python
    TIMEOUT 120)
endfunction()

# Need no server: the client alone, a scripted fake peer, a dead endpoint.
foreach(module test_package test_transport test_spaces test_config test_curve)
  svc_python_test(${module})
endforeach()

if(TARGET svc-server)
  foreach(module test_env test_vector_env test_faults test_random_agent test_curve_server)
    svc_python_test(${module} "SVC_SERVER=$<TARGET_FILE:svc-server>")
  endforeach()
else()
  message(STATUS "tests/python: no svc-server target, server tests skipped")
endif()
