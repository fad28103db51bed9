#include "svc/agent/categorical.h"

namespace svc::agent {

std::uint8_t sample_categorical(const nn::Matrix& probabilities, Eigen::Index column,
                                nn::Rng& rng) {
  const double u = rng.uniform();
  double acc = 0.0;
  const Eigen::Index n = probabilities.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    acc += static_cast<double>(probabilities(i, column));
    if (u < acc) return static_cast<std::uint8_t>(i);
  }
  // Rounding left the sum a little under 1: the last action with any probability.
  for (Eigen::Index i = n; i-- > 0;)
    if (probabilities(i, column) > 0) return static_cast<std::uint8_t>(i);
  return 0;
}

std::uint8_t argmax_categorical(const nn::Matrix& probabilities, Eigen::Index column) {
  Eigen::Index best = 0;
  probabilities.col(column).maxCoeff(&best);
  return static_cast<std::uint8_t>(best);
}

std::uint8_t choose_action(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng,
                           bool deterministic) {
  return deterministic ? argmax_categorical(probabilities, column)
                       : sample_categorical(probabilities, column, rng);
}

}  // namespace svc::agent
