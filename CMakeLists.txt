cmake_minimum_required(VERSION 3.25)
project(svc VERSION 0.1.0 DESCRIPTION "Smart vacuum cleaner RL environment server" LANGUAGES CXX)

# Release unless the user asks otherwise: the simulator's speed is part of the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Components can be left out, e.g. a client-only build needs neither OpenCV nor Eigen.
option(SVC_BUILD_SERVER "Build the simulator library and svc-server" ON)
option(SVC_BUILD_CLIENT "Build the C++ and Python client libraries" ON)
option(SVC_BUILD_AGENT "Build the agents (svc-agent)" ON)
option(SVC_BUILD_TESTS "Build the test suite" ON)
option(SVC_BUILD_BENCH "Build the benchmark programs" ON)
option(SVC_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SVC_FUZZ "Build the libFuzzer harness (needs clang; see scripts/fuzz.sh)" OFF)

# Warnings are per target (svc_warnings), not global flags, so generated code keeps its own.
add_library(svc_warnings INTERFACE)
target_compile_options(svc_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(SVC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's flow analysis is confused by ASan's instrumentation (false -Wmaybe-uninitialized
  # in libstdc++'s <regex> and <functional>); the plain build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(svc_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)

if(SVC_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  # Every Catch2 test executable registers its cases through this: a CTest entry whose
  # filter matches no case must fail, not pass with "No tests ran" (a `;` in a case's name
  # splits it in CMake's lists, and such cases silently never ran).
  function(svc_catch_tests target)
    catch_discover_tests(${target} EXTRA_ARGS --warn NoTests ${ARGN})
  endfunction()
endif()

add_subdirectory(proto)
add_subdirectory(curve)
add_subdirectory(process)
if(SVC_BUILD_SERVER)
  add_subdirectory(server)
endif()
if(SVC_BUILD_CLIENT)
  add_subdirectory(client)
  add_subdirectory(client_examples)
endif()
if(SVC_BUILD_AGENT)
  add_subdirectory(agent)
endif()
if(SVC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SVC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SVC_FUZZ)
  add_subdirectory(fuzz)
endif()
