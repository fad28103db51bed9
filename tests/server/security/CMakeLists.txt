# CurveZMQ and bind tests against a real svc-server.
if(NOT TARGET svc-server OR NOT TARGET svc_client)
  return()
endif()
add_executable(curve_tests curve_test.cc)
target_link_libraries(curve_tests PRIVATE svc_server_process svc_client svc_curve Catch2::Catch2WithMain
                                          Threads::Threads svc_warnings)
target_compile_definitions(curve_tests PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
add_dependencies(curve_tests svc-server)
svc_catch_tests(curve_tests TEST_PREFIX "security: ")
