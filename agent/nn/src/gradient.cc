#include "svc/nn/gradient.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace svc::nn {

double clip_grad_norm(const std::vector<Parameter>& params, double max_norm) {
  double sq = 0.0;
  for (const auto& p : params) sq += static_cast<double>(p.grad->squaredNorm());
  const double norm = std::sqrt(sq);
  if (norm > max_norm && norm > 0.0) {
    const auto scale = static_cast<Scalar>(max_norm / norm);
    for (const auto& p : params) *p.grad *= scale;
  }
  return norm;
}

Scalar clip_scale(double norm, double max_norm) {
  return norm > max_norm && norm > 0.0 ? static_cast<Scalar>(max_norm / norm) : Scalar(1);
}

double clip_and_step(Optimizer& optimizer, const std::vector<Parameter>& params, double max_norm) {
  double sq = 0.0;
  for (const auto& p : params) sq += static_cast<double>(p.grad->squaredNorm());
  const double norm = std::sqrt(sq);
  optimizer.begin_step(params);
  optimizer.step_part(params, 0, params.size(), clip_scale(norm, max_norm));
  return norm;
}

void zero_grad(const std::vector<Parameter>& params) {
  for (const auto& p : params) p.grad->setZero();
}

namespace {

void check_same_shapes(const char* what, const std::vector<Parameter>& target,
                       const std::vector<Parameter>& source) {
  if (target.size() != source.size())
    throw std::invalid_argument(std::string(what) + ": networks differ in parameter count");
  for (std::size_t i = 0; i < target.size(); ++i)
    if (target[i].value->rows() != source[i].value->rows() ||
        target[i].value->cols() != source[i].value->cols())
      throw std::invalid_argument(std::string(what) + ": parameter " + source[i].name +
                                  " differs in shape");
}

}  // namespace

void soft_update(const std::vector<Parameter>& target, const std::vector<Parameter>& source,
                 double tau) {
  check_same_shapes("soft_update", target, source);
  const auto t = static_cast<Scalar>(tau);
  for (std::size_t i = 0; i < target.size(); ++i)
    *target[i].value = t * *source[i].value + (Scalar(1) - t) * *target[i].value;
}

void copy_values(const std::vector<Parameter>& target, const std::vector<Parameter>& source) {
  check_same_shapes("copy_values", target, source);
  for (std::size_t i = 0; i < target.size(); ++i) *target[i].value = *source[i].value;
}

}  // namespace svc::nn
