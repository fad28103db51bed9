# client_rate: the C++ side of client_bench.py's Python-vs-C++ client comparison.
if(TARGET svc_client)
  add_executable(client_rate client_rate.cc)
  target_link_libraries(client_rate PRIVATE svc_client svc_warnings)
endif()
