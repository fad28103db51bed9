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

namespace {

Dense* first_dense_or_null(const std::vector<std::unique_ptr<Layer>>& layers) {
  return layers.empty() ? nullptr : dynamic_cast<Dense*>(layers.front().get());
}

Dense& first_dense(const std::vector<std::unique_ptr<Layer>>& layers) {
  Dense* dense = first_dense_or_null(layers);
  if (!dense) throw std::logic_error("sequential: the first layer is not a dense layer");
  return *dense;
}

}  // namespace

int Sequential::layers_by_columns(int columns) const {
  if (!first_dense_or_null(layers_) || columns < 1) return 0;
  std::size_t depth = 1;
  while (depth < layers_.size() && layers_[depth]->column_wise(columns)) ++depth;
  return static_cast<int>(depth);
}

Matrix Sequential::forward_first(const SparseBatch& x, int first, int count) const {
  return first_dense(layers_).forward_columns(x, first, count);
}

std::vector<Matrix> Sequential::forward_leading(const SparseBatch& x, int first, int count,
                                                int depth) {
  if (depth < 1 || depth > layers_by_columns(count))
    throw std::logic_error("sequential: " + std::to_string(depth) +
                           " layers do not give the same bits " + std::to_string(count) +
                           " columns at a time");
  std::vector<Matrix> out;
  out.reserve(static_cast<std::size_t>(depth));
  out.push_back(forward_first(x, first, count));
  for (std::size_t i = 1; i < static_cast<std::size_t>(depth); ++i)
    out.push_back(layers_[i]->forward(out.back(), Mode::kInference));
  return out;
}

Matrix Sequential::forward_rest(const SparseBatch& x, std::span<const Matrix> leading, Mode mode) {
  Dense& dense = first_dense(layers_);
  const std::size_t depth = leading.size();
  if (depth < 1 || depth > layers_.size())
    throw std::invalid_argument("sequential: no leading layer's output, or too many");
  if (leading[0].rows() != dense.weight().rows())
    throw std::invalid_argument("sequential: the first layer's output does not fit the batch");
  for (std::size_t i = 0; i < depth; ++i) {
    if (leading[i].cols() != x.cols())
      throw std::invalid_argument("sequential: a leading layer's output does not fit the batch");
    if (i > 0 &&
        leading[i].rows() != layers_[i]->output_size(static_cast<int>(leading[i - 1].rows())))
      throw std::invalid_argument("sequential: a leading layer's output has the wrong size");
  }
  dense.keep_for_backward(x, mode);
  for (std::size_t i = 1; i < depth; ++i) layers_[i]->keep_for_backward(leading[i - 1], mode);
  Matrix h = leading[depth - 1];
  for (std::size_t i = depth; i < layers_.size(); ++i) h = layers_[i]->forward(h, mode);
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
