# The agents: agent/nn (the Eigen network library), the algorithms (agent/algos), the greedy
# planner (agent/planner, when present) and the svc-agent program (agent/cli).

# The networks are a few matrix products per step; vector instructions of the build machine
# make them several times faster. Every agent target gets the same flags through svc_nn, so
# Eigen's inline code is compiled one way in the whole program.
option(SVC_AGENT_NATIVE "Compile the agents for this machine's CPU (-march=native)" ON)
add_library(svc_agent_arch INTERFACE)
if(SVC_AGENT_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SVC_HAVE_MARCH_NATIVE)
  if(SVC_HAVE_MARCH_NATIVE)
    # Not AVX-512: GCC 12 warns (falsely) inside its AVX-512 intrinsics as Eigen uses them, and
    # 256-bit AVX2 + FMA is as fast for matrices this size.
    target_compile_options(svc_agent_arch INTERFACE -march=native -mno-avx512f)
  endif()
endif()

set(SVC_AGENT_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "agent/ sources")
add_subdirectory(nn)
target_link_libraries(svc_nn PUBLIC svc_agent_arch)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planner/CMakeLists.txt)
  add_subdirectory(planner)
endif()
add_subdirectory(record)

# The algorithms and the program speak to the environment only through the client library.
if(TARGET svc_client)
  add_subdirectory(algos)
  add_subdirectory(cli)
else()
  message(STATUS "svc_client not built: the agents and svc-agent are left out")
endif()
