# Benchmark programs: each prints readable lines and, last, one JSON object.
# moves.h: the moves every benchmark that steps a server makes.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET svc_sim)
  add_executable(sim_bench sim_bench.cc)
  target_link_libraries(sim_bench PRIVATE svc_sim svc_warnings)
endif()
add_subdirectory(wire)
add_subdirectory(agent)
add_subdirectory(python)
