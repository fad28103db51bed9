# The network library's tests run on a double-precision build of the same sources: central
# finite differences in float would hide real gradient bugs under rounding noise.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
if(NOT TARGET svc_nn)
  return()
endif()

add_library(svc_nn_f64 STATIC ${SVC_NN_SOURCES_ABS}
  ${SVC_AGENT_SOURCE_DIR}/algos/src/svc_a2c_networks.cc)
target_include_directories(svc_nn_f64 PUBLIC ${SVC_NN_INCLUDE_DIR}
  ${SVC_AGENT_SOURCE_DIR}/algos/include)
target_compile_definitions(svc_nn_f64 PUBLIC SVC_NN_SCALAR=double)
target_link_libraries(svc_nn_f64 PUBLIC Eigen3::Eigen svc_agent_arch svc_checkpoint_proto
  PRIVATE ZLIB::ZLIB svc_warnings)

add_executable(svc_nn_tests
  rng_test.cc
  layer_gradient_test.cc
  loss_test.cc
  network_gradient_test.cc
  optimizer_test.cc
  checkpoint_test.cc
  sparse_test.cc
  ppo_loss_test.cc
)
target_link_libraries(svc_nn_tests PRIVATE svc_nn_f64 Catch2::Catch2WithMain svc_warnings)
svc_catch_tests(svc_nn_tests TEST_PREFIX "nn: ")
