# svc's getpid() compiled into a test of its own: it replaces libc's for the whole executable,
# as it does in svc-server and svc-agent.
add_executable(process_id_tests process_id_test.cc)
target_link_libraries(process_id_tests PRIVATE svc_process_id Catch2::Catch2WithMain Threads::Threads
                                               svc_warnings)
svc_catch_tests(process_id_tests TEST_PREFIX "process_id: ")
