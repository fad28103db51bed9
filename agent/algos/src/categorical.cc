#include "svc/agent/categorical.h"

#include <cmath>

namespace svc::agent {
namespace {

// An index of [0, n) drawn with probability weight(i) / total, from one uniform number: the
// first whose running sum of weights passes it. An index of weight 0 is never drawn.
template <class Weight>
std::uint8_t draw(Eigen::Index n, double total, Weight weight, nn::Rng& rng) {
  const double u = rng.uniform() * total;
  double acc = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    acc += weight(i);
    if (u < acc) return static_cast<std::uint8_t>(i);
  }
  // Rounding left the sum a little under the total: the last index with any weight.
  for (Eigen::Index i = n; i-- > 0;)
    if (weight(i) > 0) return static_cast<std::uint8_t>(i);
  return 0;
}

}  // namespace

std::uint8_t sample_categorical(const nn::Matrix& probabilities, Eigen::Index column,
                                nn::Rng& rng) {
  // A total of 1 leaves the uniform number exactly as drawn.
  return draw(
      probabilities.rows(), 1.0,
      [&](Eigen::Index i) { return static_cast<double>(probabilities(i, column)); }, rng);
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
  // A masked action (probability 0) keeps weight 0, so stays impossible at any temperature.
  const double exponent = 1.0 / temperature;
  auto weight = [&](Eigen::Index i) {
    return std::pow(static_cast<double>(probabilities(i, column)), exponent);
  };
  const Eigen::Index n = probabilities.rows();
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) total += weight(i);
  return draw(n, total, weight, rng);
}

std::uint8_t choose_action(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng,
                           const ActionChoice& choice) {
  return choice.most_likely ? argmax_categorical(probabilities, column)
                            : sample_categorical_at(probabilities, column, choice.temperature, rng);
}

}  // namespace svc::agent
