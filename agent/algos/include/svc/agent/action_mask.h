// Invalid-action masking (Huang & Ontañón 2022): a move the robot's sensor shows to end in a
// wall gets probability 0. The policy's softmax sees a logit far below the others, so such
// a move is never sampled and its share of the gradient is exactly 0; the other moves share
// the probability as if it did not exist.
#pragma once

#include <cstdint>

#include "svc/nn/scalar.h"

namespace svc::agent {

// Masks, in column `column` of a policy's logits, the moves 0..3 whose bit is set in
// `blocked` (blocked_moves() in observation_queries.h). With every row masked the column is
// uniform: the caller decides then (the learners STOP when walled in).
inline void mask_moves(nn::Matrix& logits, Eigen::Index column, std::uint8_t blocked) {
  const auto kMasked = static_cast<nn::Scalar>(-1e9);
  for (Eigen::Index a = 0; a < 4 && a < logits.rows(); ++a)
    if (blocked >> a & 1) logits(a, column) = kMasked;
}

// Residual policy learning (Silver et al. 2018, over a hand-written controller): adds `prior`
// to the logits of the actions whose bit is set in `favoured` (compass_actions() in
// observation_queries.h), so the policy starts as the controller does and learns where to
// depart from it. The prior is a constant: the gradient of every logit is unchanged.
inline void favour_actions(nn::Matrix& logits, Eigen::Index column, std::uint8_t favoured,
                           double prior) {
  for (Eigen::Index a = 0; a < logits.rows() && a < 8; ++a)
    if (favoured >> a & 1) logits(a, column) += static_cast<nn::Scalar>(prior);
}

}  // namespace svc::agent
