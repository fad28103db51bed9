# The agents: agent/nn (the Eigen network library), the algorithms (agent/algos), the greedy
# planner (agent/planner) and the svc-agent program (agent/cli).

# The networks are a few matrix products per step; vector instructions make them several times
# faster. Every agent target gets the same flags through svc_nn, so Eigen's inline code is
# compiled one way in the whole program. SVC_AGENT_ARCH is the -march of the agents: "native"
# (the default: this machine's CPU) or a named level such as x86-64-v3 (AVX2 + FMA), which the
# container image is built for so that it runs on any x86-64 machine with AVX2, whatever CPU
# built it; empty leaves the compiler's default (baseline x86-64).
set(SVC_AGENT_ARCH "native" CACHE STRING "-march for the agents: native, x86-64-v3, ... or empty")
add_library(svc_agent_arch INTERFACE)
if(SVC_AGENT_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${SVC_AGENT_ARCH} SVC_AGENT_ARCH_SUPPORTED)
  if(NOT SVC_AGENT_ARCH_SUPPORTED)
    message(FATAL_ERROR "SVC_AGENT_ARCH=${SVC_AGENT_ARCH}: the compiler does not take -march=${SVC_AGENT_ARCH}")
  endif()
  target_compile_options(svc_agent_arch INTERFACE -march=${SVC_AGENT_ARCH})
  if(SVC_AGENT_ARCH STREQUAL "native")
    # Not AVX-512: GCC 12 warns (falsely) inside its AVX-512 intrinsics as Eigen uses them, and
    # 256-bit AVX2 + FMA is as fast for matrices this size.
    target_compile_options(svc_agent_arch INTERFACE -mno-avx512f)
  endif()
endif()

set(SVC_AGENT_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "agent/ sources")
add_subdirectory(nn)
target_link_libraries(svc_nn PUBLIC svc_agent_arch)

add_subdirectory(planner)
add_subdirectory(record)

# The algorithms and the program speak to the environment only through the client library.
if(TARGET svc_client)
  add_subdirectory(algos)
  add_subdirectory(cli)
else()
  message(STATUS "svc_client not built: the agents and svc-agent are left out")
endif()
