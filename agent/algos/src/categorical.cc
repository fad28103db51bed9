#include "svc/agent/categorical.h"

#include <algorithm>
#include <cmath>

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

std::uint8_t sample_categorical_at(const nn::Matrix& probabilities, Eigen::Index column,
                                   double temperature, nn::Rng& rng) {
  // Temperature 1 keeps sample_categorical's own sums, so the policy as trained draws the
  // same actions from the same seed whichever way it is asked for.
  if (temperature == 1.0) return sample_categorical(probabilities, column, rng);
  const double exponent = 1.0 / temperature;
  const Eigen::Index n = probabilities.rows();
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    total += std::pow(static_cast<double>(probabilities(i, column)), exponent);
  const double u = rng.uniform() * total;
  double acc = 0.0;
  Eigen::Index last = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = std::pow(static_cast<double>(probabilities(i, column)), exponent);
    if (w <= 0) continue;  // a masked action (probability 0) stays impossible at any temperature
    acc += w;
    last = i;
    if (u < acc) return static_cast<std::uint8_t>(i);
  }
  return static_cast<std::uint8_t>(std::max<Eigen::Index>(last, 0));
}

std::uint8_t choose_action(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng,
                           const ActionChoice& choice) {
  return choice.most_likely ? argmax_categorical(probabilities, column)
                            : sample_categorical_at(probabilities, column, choice.temperature, rng);
}

}  // namespace svc::agent
