# The agents: agent/nn (the Eigen network library), the algorithms (agent/algos), the greedy
# planner (agent/planner) and the svc-agent program (agent/cli).

# The networks are a few matrix products per step; vector instructions make them several times
# faster. Every agent target gets the same flags through svc_nn, so Eigen's inline code is
# compiled one way in the whole program. SVC_AGENT_ARCH is the -march of the agents, and the
# floating point of training depends on it (which products fuse multiply and add, which
# kernels Eigen picks), so by default it is a fixed level, not the building CPU: x86-64-v3
# (AVX2 + FMA) tuned for no CPU in particular (-mtune=generic). Built so, a training with the
# same seed gives the same weights on every x86-64 machine that can run it (any with AVX2:
# tests/agent/cli/isa_test.cc trains natively and under an emulated Haswell and compares).
# "native" is an opt-in for benchmarking this machine's CPU (results then follow it); empty
# leaves the compiler's baseline (x86-64, no AVX).
set(SVC_AGENT_ARCH "x86-64-v3" CACHE STRING
  "-march for the agents: x86-64-v3 (default, reproducible), native, ... or empty")
add_library(svc_agent_arch INTERFACE)
# And the same bits from the same instructions: Eigen's EIGEN_FAST_MATH (on by default) takes
# a float vector's square root (RMSprop's and Adam's sqrt(v)) from the CPU's approximate
# reciprocal square root (vrsqrtps) and one Newton step. That instruction's result is not
# fixed by the ISA: AMD, Intel and emulators answer differently, and training follows. Off,
# sqrt is IEEE's, correctly rounded everywhere.
target_compile_definitions(svc_agent_arch INTERFACE EIGEN_FAST_MATH=0)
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
  else()
    target_compile_options(svc_agent_arch INTERFACE -mtune=generic)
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
