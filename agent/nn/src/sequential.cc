#include "svc/nn/sequential.h"

#include <stdexcept>

#include "svc/nn/dense.h"
#include "svc/nn/dropout.h"
#include "svc/nn/gradient.h"

namespace svc::nn {

Matrix Sequential::forward(const Matrix& x, Mode mode) {
  Matrix h = x;
  for (auto& layer : layers_) h = layer->forward(h, mode);
  return h;
}

Matrix Sequential::forward(const SparseBatch& x, Mode mode) {
  if (layers_.empty()) throw std::invalid_argument("sequential: no layer takes the sparse input");
  Matrix h = layers_.front()->forward(x, mode);
  for (std::size_t i = 1; i < layers_.size(); ++i) h = layers_[i]->forward(h, mode);
  return h;
}

bool Sequential::first_layer_by_columns() const {
  return !layers_.empty() && dynamic_cast<const Dense*>(layers_.front().get()) != nullptr;
}

namespace {

Dense& first_dense(const std::vector<std::unique_ptr<Layer>>& layers) {
  auto* dense = layers.empty() ? nullptr : dynamic_cast<Dense*>(layers.front().get());
  if (!dense) throw std::logic_error("sequential: the first layer is not a dense layer");
  return *dense;
}

}  // namespace

Matrix Sequential::forward_first(const SparseBatch& x, int first, int count) const {
  return first_dense(layers_).forward_columns(x, first, count);
}

Matrix Sequential::forward_rest(const SparseBatch& x, const Matrix& first_output, Mode mode) {
  Dense& dense = first_dense(layers_);
  if (first_output.cols() != x.cols() || first_output.rows() != dense.weight().rows())
    throw std::invalid_argument("sequential: the first layer's output does not fit the batch");
  dense.keep_for_backward(x, mode);
  Matrix h = first_output;
  for (std::size_t i = 1; i < layers_.size(); ++i) h = layers_[i]->forward(h, mode);
  return h;
}

Matrix Sequential::backward(const Matrix& grad_out, bool need_input_grad) {
  Matrix g = grad_out;
  for (std::size_t i = layers_.size(); i-- > 0;) {
    // Below the first layer with parameters nothing needs a gradient unless the caller does.
    bool needed = need_input_grad;
    for (std::size_t k = 0; k < i && !needed; ++k) needed = !layers_[k]->parameters().empty();
    g = layers_[i]->backward(g, needed);
    if (!needed) break;
  }
  return g;
}

std::vector<Parameter> Sequential::parameters() {
  std::vector<Parameter> all;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    for (auto p : layers_[i]->parameters()) {
      p.name = std::to_string(i) + "." + p.name;
      all.push_back(p);
    }
  }
  return all;
}

void Sequential::zero_grad() {
  nn::zero_grad(parameters());
}

void Sequential::reseed_dropout(std::uint64_t seed) {
  for (std::size_t i = 0; i < layers_.size(); ++i)
    if (auto* d = dynamic_cast<Dropout*>(layers_[i].get())) d->reseed(seed + i);
}

std::string Sequential::describe() const {
  std::string s = "in=" + std::to_string(input_size_);
  for (const auto& layer : layers_) s += " | " + layer->describe();
  return s;
}

int Sequential::output_size() const {
  int n = input_size_;
  for (const auto& layer : layers_) n = layer->output_size(n);
  return n;
}

}  // namespace svc::nn
