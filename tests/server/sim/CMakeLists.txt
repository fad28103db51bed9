add_executable(sim_tests
  config_test.cc
  world_test.cc
  sensor_test.cc
  map_test.cc
  rooms_generator_test.cc
  map_file_test.cc
  determinism_test.cc
  vector_env_test.cc
  heap_bytes_test.cc
  render_test.cc
  cell_test.cc
  explored_map_test.cc
  block_grid_test.cc
  memory_observation_test.cc
  distance_field_test.cc
  compass_test.cc
)
target_link_libraries(sim_tests PRIVATE svc_sim svc_warnings Catch2::Catch2WithMain)
target_compile_definitions(sim_tests PRIVATE SVC_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}")
svc_catch_tests(sim_tests TEST_PREFIX "sim: ")
