# Reliability under load and faults: programs that drive a real svc-server over loopback.
# CTest runs their short forms; README gives the long runs' figures.
if(NOT TARGET svc-server)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(cppzmq REQUIRED)
add_executable(load_test load_test.cc)
target_link_libraries(load_test PRIVATE svc_server_process svc_sim svc_proto cppzmq CLI11::CLI11
                                        Threads::Threads svc_warnings)
add_test(NAME "reliability: load 64 clients x 300 steps"
         COMMAND load_test --server $<TARGET_FILE:svc-server> --clients 64 --steps 300)

add_executable(fault_tests fault_test.cc)
target_link_libraries(fault_tests PRIVATE svc_server_process svc_client svc_proto cppzmq
                                          Catch2::Catch2WithMain Threads::Threads svc_warnings)
target_compile_definitions(fault_tests PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
add_dependencies(fault_tests svc-server)
svc_catch_tests(fault_tests TEST_PREFIX "reliability: ")
