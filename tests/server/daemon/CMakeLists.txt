# svc-server: the dispatch core in-process, and the daemon as a real process on loopback.
find_package(cppzmq REQUIRED)
add_executable(daemon_core_tests server_core_test.cc env_config_test.cc request_cost_test.cc
                                 batch_wire_test.cc)
target_link_libraries(daemon_core_tests PRIVATE svc_server_core Catch2::Catch2WithMain svc_warnings)
svc_catch_tests(daemon_core_tests TEST_PREFIX "daemon_core: ")

add_executable(daemon_process_tests server_process_test.cc socket_loop_test.cc metrics_test.cc)
# svc_server_core for the configuration mapping, to step the same envs in-process.
target_link_libraries(daemon_process_tests
  PRIVATE svc_server_process svc_server_core svc_client cppzmq Catch2::Catch2WithMain
          Threads::Threads svc_warnings)
target_compile_definitions(daemon_process_tests PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>"
                                                   SVC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(daemon_process_tests svc-server)
# promtool (Debian's prometheus) checks the metrics page where it is installed; a test that
# cannot run it says so and counts as skipped.
svc_catch_tests(daemon_process_tests TEST_PREFIX "daemon_process: "
                PROPERTIES TIMEOUT 120 SKIP_REGULAR_EXPRESSION "promtool is not installed")
