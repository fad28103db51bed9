# The Python client's tests: unittest modules run by Debian's /usr/bin/python3 (the Python
# that has python3-zmq, python3-protobuf and python3-numpy; a pyenv python3 earlier on PATH
# would not). Each module that needs a server starts a real svc-server on a free loopback
# port and stops it after.
find_program(SVC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SVC_SYSTEM_PYTHON)
  message(STATUS "tests/client/python: /usr/bin/python3 not found, Python client tests skipped")
  return()
endif()

# The simulator library in process, for the tests that compare the client's bytes with it.
add_executable(svc-sim-trace sim_trace.cc)
target_link_libraries(svc-sim-trace PRIVATE svc_sim svc_warnings)

set(SVC_PY_TEST_ENV
  "PYTHONPATH=${SVC_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "SVC_PYTHON_DIR=${SVC_PYTHON_DIR}"
  "SVC_RANDOM_AGENT=${SVC_RANDOM_AGENT_PY}"
  "SVC_PPO_TORCH=${SVC_PPO_TORCH_PY}"
  "SVC_SIM_TRACE=$<TARGET_FILE:svc-sim-trace>")

# svc_python_test(module [LEARNING] [env...]): LEARNING labels a training test `learning`
# (CI's sanitizer pass skips those) and gives it the learning tests' timeout.
function(svc_python_test module)
  set(labels python)
  set(timeout 120)
  set(env ${ARGN})
  if(env AND "${ARGV1}" STREQUAL "LEARNING")
    list(REMOVE_AT env 0)
    list(APPEND labels learning)
    set(timeout 600)
  endif()
  add_test(NAME python.${module}
    COMMAND ${SVC_SYSTEM_PYTHON} -B -m unittest -v ${module}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(env ${SVC_PY_TEST_ENV} ${env})  # a later PYTHONPATH replaces the default one
  set_tests_properties(python.${module} PROPERTIES
    ENVIRONMENT "${env}"
    LABELS "${labels}"
    TIMEOUT ${timeout})
endfunction()

# Need no server: the client alone, a scripted fake peer, a dead endpoint.
foreach(module test_package test_transport test_spaces test_config test_curve test_vocabulary
    test_wire)
  svc_python_test(${module})
endforeach()

if(NOT TARGET svc-server)
  message(STATUS "tests/client/python: no svc-server target, server tests skipped")
  return()
endif()
set(SVC_SERVER_ENV "SVC_SERVER=$<TARGET_FILE:svc-server>")
foreach(module test_env test_vector_env test_faults test_random_agent test_curve_server test_install
    test_memory_observation)
  svc_python_test(${module} ${SVC_SERVER_ENV})
endforeach()
# The PyTorch PPO example, trained briefly (Debian's python3-torch; skipped without it).
svc_python_test(test_ppo_example LEARNING ${SVC_SERVER_ENV})

# Gymnasium is not a Debian package: the vendored copy beside the checkout, when it is there
# (test_gymnasium skips with a clear message when it is not).
set(SVC_GYMNASIUM_DIR ${PROJECT_SOURCE_DIR}/../shared/vendor/gymnasium-1.3.0)
cmake_path(NORMAL_PATH SVC_GYMNASIUM_DIR)
add_test(NAME python.test_gymnasium
  COMMAND ${SVC_SYSTEM_PYTHON} -B -m unittest -v test_gymnasium
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.test_gymnasium PROPERTIES
  ENVIRONMENT "PYTHONPATH=${SVC_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}:${SVC_GYMNASIUM_DIR};PYTHONDONTWRITEBYTECODE=1;${SVC_SERVER_ENV}"
  LABELS python
  TIMEOUT 120)

# Stable-Baselines3 is not a Debian package either: the vendored copy (with the vendored
# Gymnasium it runs on), when it is there; both modules skip with a message when it is not.
# test_sb3 checks the VecEnv's conventions (cheap); test_sb3_learning trains A2C and PPO.
set(SVC_SB3_DIR ${PROJECT_SOURCE_DIR}/../shared/vendor/stable-baselines3-2.4.1)
cmake_path(NORMAL_PATH SVC_SB3_DIR)
set(SVC_SB3_PYTHONPATH "PYTHONPATH=${SVC_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}:${SVC_SB3_DIR}:${SVC_GYMNASIUM_DIR}")
svc_python_test(test_sb3 ${SVC_SERVER_ENV} ${SVC_SB3_PYTHONPATH})
svc_python_test(test_sb3_learning LEARNING ${SVC_SERVER_ENV} ${SVC_SB3_PYTHONPATH})
