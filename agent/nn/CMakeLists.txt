# svc_nn: the small feed-forward network library the agents train with (Eigen).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Checkpoints are a protobuf message (svc_checkpoint_proto) checksummed with zlib's CRC-32.
find_package(ZLIB REQUIRED)

set(SVC_NN_SOURCES
  src/rng.cc
  src/layer.cc
  src/sparse.cc
  src/init.cc
  src/product_blocking.cc
  src/dense.cc
  src/split_dense.cc
  src/relu.cc
  src/sigmoid.cc
  src/softmax.cc
  src/dropout.cc
  src/sequential.cc
  src/mse.cc
  src/policy_gradient.cc
  src/optimizer.cc
  src/ppo_loss.cc
  src/adam.cc
  src/rmsprop.cc
  src/gradient.cc
  src/atomic_file.cc
  src/checkpoint.cc
)
list(APPEND SVC_NN_SOURCES src/mlp.cc)
# Kept for the double-precision test build (tests/agent/nn), which compiles them again.
list(TRANSFORM SVC_NN_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE _abs)
set(SVC_NN_SOURCES_ABS ${_abs} CACHE INTERNAL "svc_nn sources, absolute")
set(SVC_NN_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE INTERNAL "svc_nn headers")

add_library(svc_nn STATIC ${SVC_NN_SOURCES})
add_library(svc::nn ALIAS svc_nn)
target_include_directories(svc_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(svc_nn PUBLIC Eigen3::Eigen svc_checkpoint_proto PRIVATE ZLIB::ZLIB
  svc_warnings)
