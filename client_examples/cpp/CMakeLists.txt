# A minimal svc client: a random agent. Builds on its own against an installed svc_client
#   cmake -S client_examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
# and inside the main build, where svc::client is already a target.
cmake_minimum_required(VERSION 3.25)
project(svc_random_agent LANGUAGES CXX)

if(NOT TARGET svc::client)
  find_package(svc_client REQUIRED)
endif()

add_executable(svc_random_agent random_agent.cc)
target_compile_features(svc_random_agent PRIVATE cxx_std_20)
target_link_libraries(svc_random_agent PRIVATE svc::client)
