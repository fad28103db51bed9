# wire_bench: the protocol's cost against a bare ZeroMQ round trip, on a server it starts.
if(TARGET svc-server AND TARGET svc_client)
  find_package(cppzmq REQUIRED)
  add_executable(wire_bench wire_bench.cc head_of_line.cc)
  target_link_libraries(wire_bench PRIVATE svc_client svc_server_process cppzmq svc_warnings)
  target_compile_definitions(wire_bench PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
  add_dependencies(wire_bench svc-server)
  # Steps and nothing else, for scripts/wire_instructions.sh.
  add_executable(step_loop step_loop.cc)
  target_link_libraries(step_loop PRIVATE svc_client svc_warnings)
endif()
