#include "svc/nn/init.h"

#include <cmath>

namespace svc::nn {

void initialize(Matrix& w, Init init, Rng& rng) {
  const double fan_out = static_cast<double>(w.rows());
  const double fan_in = static_cast<double>(w.cols());
  switch (init) {
    case Init::kGlorotUniform: {
      const double limit = std::sqrt(6.0 / (fan_in + fan_out));
      for (Eigen::Index j = 0; j < w.cols(); ++j)
        for (Eigen::Index i = 0; i < w.rows(); ++i)
          w(i, j) = static_cast<Scalar>((2.0 * rng.uniform() - 1.0) * limit);
      break;
    }
    case Init::kHeNormal: {
      const double sd = std::sqrt(2.0 / fan_in);
      for (Eigen::Index j = 0; j < w.cols(); ++j)
        for (Eigen::Index i = 0; i < w.rows(); ++i)
          w(i, j) = static_cast<Scalar>(rng.normal() * sd);
      break;
    }
    case Init::kZero:
      w.setZero();
      break;
  }
}

std::string_view to_string(Init init) {
  switch (init) {
    case Init::kGlorotUniform:
      return "glorot_uniform";
    case Init::kHeNormal:
      return "he_normal";
    case Init::kZero:
      return "zero";
  }
  return "?";
}

}  // namespace svc::nn
