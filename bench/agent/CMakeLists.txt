# agent_bench: training throughput of each algorithm against a local svc-server it starts.
if(TARGET svc_agent_cli AND TARGET svc-server AND TARGET svc_server_process)
  add_executable(agent_bench agent_bench.cc)
  target_link_libraries(agent_bench PRIVATE svc_agent_cli svc_server_process svc_warnings)
  target_compile_definitions(agent_bench PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
  add_dependencies(agent_bench svc-server)
endif()
