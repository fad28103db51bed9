# agent_bench: training throughput of each algorithm against a local svc-server it starts;
# checkpoint_bench: what a checkpoint of each learner costs. CLI11 parses their flags, so a
# mistyped one is an error instead of a run with the defaults.
find_package(CLI11 REQUIRED)
if(TARGET svc_agent_cli AND TARGET svc-server AND TARGET svc_server_process)
  add_executable(agent_bench agent_bench.cc)
  # svc_process_id: the learners measured as svc-agent runs them.
  target_link_libraries(agent_bench PRIVATE svc_agent_cli svc_server_process svc_process_id CLI11::CLI11
                                            svc_warnings)
  target_compile_definitions(agent_bench PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
  add_dependencies(agent_bench svc-server)

  # checkpoint_bench: size, save and load time of each learner's checkpoint.
  add_executable(checkpoint_bench checkpoint_bench.cc)
  target_link_libraries(checkpoint_bench PRIVATE svc_agent_cli svc_server_process CLI11::CLI11
                        svc_warnings)
  target_compile_definitions(checkpoint_bench PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
  add_dependencies(checkpoint_bench svc-server)
endif()

# nn_bench: the sparse first layer on its own, per sample.
if(TARGET svc_nn)
  add_executable(nn_bench nn_bench.cc)
  target_link_libraries(nn_bench PRIVATE svc_nn CLI11::CLI11 svc_warnings)
endif()
