# The C++ client against a real svc-server process on a free loopback port.
find_package(cppzmq REQUIRED)
if(TARGET svc-server)
  add_executable(client_tests client_test.cc remote_vector_env_test.cc config_field_test.cc
    memory_observation_test.cc response_reader_test.cc reset_seeds_test.cc
    batch_decode_test.cc)
  target_link_libraries(client_tests
    PRIVATE svc_client svc_server_process svc_sim Catch2::Catch2WithMain svc_warnings)
  # The reply reader is the library's own, not in its public headers.
  target_include_directories(client_tests PRIVATE ${PROJECT_SOURCE_DIR}/client/src)
  target_compile_definitions(client_tests PRIVATE SVC_SERVER_BINARY="$<TARGET_FILE:svc-server>")
  add_dependencies(client_tests svc-server)
  svc_catch_tests(client_tests TEST_PREFIX "client: " PROPERTIES TIMEOUT 120)
endif()

add_subdirectory(python)
