# Benchmark programs: each prints readable lines and, last, one JSON object.
if(TARGET svc_sim)
  add_executable(sim_bench sim_bench.cc)
  target_link_libraries(sim_bench PRIVATE svc_sim svc_warnings)
endif()
add_subdirectory(wire)
add_subdirectory(agent)
add_subdirectory(python)
