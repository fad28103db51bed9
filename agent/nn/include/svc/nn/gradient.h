// Operations on a whole parameter list: global-norm clipping and target-network updates.
#pragma once

#include <vector>

#include "svc/nn/layer.h"
#include "svc/nn/optimizer.h"

namespace svc::nn {

// Scales every gradient by max_norm / norm when the global L2 norm exceeds max_norm (one
// scale for all, so the update keeps its direction). Returns the norm before clipping.
double clip_grad_norm(const std::vector<Parameter>& params, double max_norm);

void zero_grad(const std::vector<Parameter>& params);

// The factor clip_grad_norm() scales the gradients by for a global norm `norm`: 1 unless it
// exceeds max_norm.
Scalar clip_scale(double norm, double max_norm);

// clip_grad_norm(), then optimizer.step(), then zero_grad(): the same new values bit for bit,
// in two passes over the gradients instead of four (Optimizer::step_part). Returns the norm
// before clipping.
double clip_and_step(Optimizer& optimizer, const std::vector<Parameter>& params, double max_norm);

// target <- tau * source + (1 - tau) * target, parameter by parameter (Polyak averaging).
// Throws std::invalid_argument if the two lists differ in count or shape.
void soft_update(const std::vector<Parameter>& target, const std::vector<Parameter>& source,
                 double tau);
// target <- source exactly (a target network's or an acting copy's refresh); throws as
// soft_update() does.
void copy_values(const std::vector<Parameter>& target, const std::vector<Parameter>& source);

}  // namespace svc::nn
