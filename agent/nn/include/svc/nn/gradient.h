// Operations on a whole parameter list: global-norm clipping and target-network updates.
#pragma once

#include <vector>

#include "svc/nn/layer.h"

namespace svc::nn {

// Scales every gradient by max_norm / norm when the global L2 norm exceeds max_norm (one
// scale for all, so the update keeps its direction). Returns the norm before clipping.
double clip_grad_norm(const std::vector<Parameter>& params, double max_norm);

void zero_grad(const std::vector<Parameter>& params);

// target <- tau * source + (1 - tau) * target, parameter by parameter (Polyak averaging).
// Throws std::invalid_argument if the two lists differ in count or shape.
void soft_update(const std::vector<Parameter>& target, const std::vector<Parameter>& source,
                 double tau);

}  // namespace svc::nn
