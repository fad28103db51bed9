// The number type and matrix shapes of the network library. Batches are columns: a batch of
// N inputs of size D is a D x N column-major matrix, so a dense layer is one W * X product.
#pragma once

#include <Eigen/Core>

// The test build compiles the same sources with double (SVC_NN_SCALAR=double) so finite
// differences are exact enough to check gradients; the agents use float for speed.
#ifndef SVC_NN_SCALAR
#define SVC_NN_SCALAR float
#endif

namespace svc::nn {

using Scalar = SVC_NN_SCALAR;
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

}  // namespace svc::nn
