# The agents' tests: each agent against a real svc-server started by the test, and the
# learning tests. (The network library's own tests are in tests/agent/nn.)
add_subdirectory(planner)
add_subdirectory(record)
if(NOT TARGET svc_agent_cli OR NOT TARGET svc-server OR NOT TARGET svc_server_process)
  return()
endif()

add_library(svc_agent_test_support INTERFACE)
target_compile_definitions(svc_agent_test_support INTERFACE
  SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>"
  SVC_AGENT_BINARY="$<TARGET_FILE:svc-agent>")
target_link_libraries(svc_agent_test_support INTERFACE svc_agent_cli svc_server_process
  Catch2::Catch2WithMain)

add_executable(svc_agent_tests agents_against_server_test.cc algos/parameters_test.cc
  algos/returns_test.cc algos/reinforce_test.cc
  algos/on_policy_rollout_test.cc algos/bumper_input_test.cc
  algos/agent_state_test.cc algos/isolation_shaping_test.cc algos/ppo_ratio_test.cc
  algos/resilient_vector_env_test.cc algos/side_thread_test.cc algos/rollout_layers_test.cc
  algos/features_test.cc algos/categorical_test.cc algos/update_lag_test.cc
  algos/gradient_clipping_test.cc
  cli/agent_process.cc
  cli/main_test.cc cli/train_resume_test.cc)
target_include_directories(svc_agent_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(svc_agent_tests PRIVATE svc_agent_test_support svc_warnings)
add_dependencies(svc_agent_tests svc-server svc-agent)
svc_catch_tests(svc_agent_tests TEST_PREFIX "agent: " PROPERTIES TIMEOUT 300)

# Learning: each learner must clean clearly more than the random walk on held-out maps.
add_executable(svc_agent_learning_tests learning_test.cc)
target_link_libraries(svc_agent_learning_tests PRIVATE svc_agent_test_support svc_warnings)
add_dependencies(svc_agent_learning_tests svc-server)
svc_catch_tests(svc_agent_learning_tests TEST_PREFIX "agent learning: "
  PROPERTIES TIMEOUT 600 LABELS learning)

# The same training on another CPU: svc-agent natively and under qemu-x86_64 -cpu Haswell
# (Debian's qemu-user). Not in the sanitized pass (label isa): qemu does not run ASan's
# shadow memory.
find_program(SVC_QEMU_X86_64 qemu-x86_64)
add_executable(svc_agent_isa_tests cli/isa_test.cc cli/agent_process.cc)
target_include_directories(svc_agent_isa_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(svc_agent_isa_tests PRIVATE svc_agent_test_support svc_warnings)
if(SVC_QEMU_X86_64)
  target_compile_definitions(svc_agent_isa_tests PRIVATE SVC_QEMU_X86_64="${SVC_QEMU_X86_64}")
endif()
add_dependencies(svc_agent_isa_tests svc-server svc-agent)
svc_catch_tests(svc_agent_isa_tests TEST_PREFIX "agent isa: " PROPERTIES TIMEOUT 900 LABELS isa)
