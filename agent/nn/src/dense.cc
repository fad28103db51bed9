#include "svc/nn/dense.h"

#include <stdexcept>

#include "svc/nn/product_blocking.h"

namespace svc::nn {

Dense::Dense(int inputs, int outputs, Init init, Rng& rng)
    : weight_(outputs, inputs),
      bias_(Matrix::Zero(outputs, 1)),
      weight_grad_(Matrix::Zero(outputs, inputs)),
      bias_grad_(Matrix::Zero(outputs, 1)) {
  if (inputs < 1 || outputs < 1) throw std::invalid_argument("dense: sizes must be positive");
  use_fixed_product_blocking();
  initialize(weight_, init, rng);
}

Matrix Dense::forward(const Matrix& x, Mode mode) {
  keep_for_backward(x, mode);  // checks the input's size
  Matrix y = weight_ * x;
  y.colwise() += bias_.col(0);
  return y;
}

void Dense::keep_for_backward(const Matrix& x, Mode mode) {
  if (x.rows() != weight_.cols())
    throw std::invalid_argument("dense: input has " + std::to_string(x.rows()) +
                                " rows, expected " + std::to_string(weight_.cols()));
  input_is_sparse_ = false;
  row_start_.clear();
  if (mode == Mode::kInference)
    input_.clear();
  else
    input_.save(x);
}

bool Dense::column_wise(int columns) const {
  return columns > 0 && columns % 4 == 0 && weight_.rows() + weight_.cols() + columns >= 20;
}

namespace {

// Output rows handled at once: 64 floats are eight AVX registers, so a chunk of a column
// accumulates in registers over all of a sample's entries and is stored once.
constexpr Eigen::Index kChunk = 64;

// out[:, j] += sum over the entries (i, v) of `entries_of(j)` of v * in[:, i], for every j,
// chunk by chunk of rows.
template <class Entries>
void accumulate_columns(const Matrix& in, Eigen::Index columns, Entries entries_of, Matrix& out) {
  const Eigen::Index rows = in.rows();
  using Chunk = Eigen::Matrix<Scalar, kChunk, 1>;
  for (Eigen::Index j = 0; j < columns; ++j) {
    const auto [index, value, count] = entries_of(j);
    Eigen::Index r = 0;
    for (; r + kChunk <= rows; r += kChunk) {
      Chunk acc = out.col(j).template segment<kChunk>(r);
      for (int e = 0; e < count; ++e)
        acc += value[e] * in.col(index[e]).template segment<kChunk>(r);
      out.col(j).template segment<kChunk>(r) = acc;
    }
    if (r < rows) {
      const Eigen::Index rest = rows - r;
      for (int e = 0; e < count; ++e)
        out.col(j).segment(r, rest) += value[e] * in.col(index[e]).segment(r, rest);
    }
  }
}

struct Entries {
  const int* index;
  const Scalar* value;
  int count;
};

}  // namespace

Matrix Dense::forward(const SparseBatch& x, Mode mode) {
  Matrix y = forward_columns(x, 0, x.cols());  // checks every entry
  index_rows(x, mode);
  return y;
}

void Dense::check_sparse(const SparseBatch& x, int first, int count) const {
  if (x.rows() != weight_.cols())
    throw std::invalid_argument("dense: sparse input has " + std::to_string(x.rows()) +
                                " rows, expected " + std::to_string(weight_.cols()));
  if (first < 0 || count < 0 || first + count > x.cols())
    throw std::out_of_range("dense: columns outside the sparse batch");
  const auto inputs = static_cast<unsigned>(weight_.cols());
  const auto& idx = x.indices();
  for (int k = x.begin(first); k < x.begin(first + count); ++k)
    if (static_cast<unsigned>(idx[static_cast<std::size_t>(k)]) >= inputs)
      throw std::invalid_argument("dense: sparse input index out of range");
}

Matrix Dense::forward_columns(const SparseBatch& x, int first, int count) const {
  check_sparse(x, first, count);
  const auto& idx = x.indices();
  const auto& val = x.values();
  // y[:, j] = b + sum of the weight columns of sample j's entries: each column on its own, so
  // a column's sums are the same whichever batch it is computed in.
  Matrix y(weight_.rows(), count);
  for (Eigen::Index j = 0; j < y.cols(); ++j) y.col(j) = bias_.col(0);
  accumulate_columns(
      weight_, count,
      [&](Eigen::Index j) {
        const int b = x.begin(first + static_cast<int>(j));
        return Entries{idx.data() + b, val.data() + b, x.end(first + static_cast<int>(j)) - b};
      },
      y);
  return y;
}

void Dense::keep_for_backward(const SparseBatch& x, Mode mode) {
  // The entries are read only to index them, so only then checked.
  check_sparse(x, 0, mode == Mode::kInference ? 0 : x.cols());
  index_rows(x, mode);
}

void Dense::index_rows(const SparseBatch& x, Mode mode) {
  input_is_sparse_ = true;
  row_start_.clear();
  if (mode == Mode::kInference) return;
  const auto inputs = static_cast<unsigned>(weight_.cols());
  const auto& idx = x.indices();
  const auto& val = x.values();
  // The entries by input row, for backward(): each weight-gradient column then gathers its
  // samples' gradients once.
  row_start_.assign(inputs + 1, 0);
  for (int k : idx) ++row_start_[static_cast<std::size_t>(k) + 1];
  for (unsigned r = 0; r < inputs; ++r) row_start_[r + 1] += row_start_[r];
  row_samples_.resize(idx.size());
  row_values_.resize(idx.size());
  std::vector<int> next(row_start_.begin(), row_start_.end() - 1);
  for (int j = 0; j < x.cols(); ++j) {
    for (int k = x.begin(j); k < x.end(j); ++k) {
      const int slot = next[static_cast<std::size_t>(idx[k])]++;
      row_samples_[static_cast<std::size_t>(slot)] = j;
      row_values_[static_cast<std::size_t>(slot)] = val[k];
    }
  }
}

Matrix Dense::backward(const Matrix& grad_out, bool need_input_grad) {
  if (input_is_sparse_) {
    if (need_input_grad) throw std::logic_error("dense: no input gradient for a sparse input");
    if (row_start_.empty()) throw std::logic_error("dense: backward() after an inference pass");
    // Weight-gradient column r gathers the output gradients of the samples that had entry r.
    accumulate_columns(
        grad_out, weight_grad_.cols(),
        [&](Eigen::Index r) {
          const int b = row_start_[static_cast<std::size_t>(r)];
          return Entries{row_samples_.data() + b, row_values_.data() + b,
                         row_start_[static_cast<std::size_t>(r) + 1] - b};
        },
        weight_grad_);
    bias_grad_ += grad_out.rowwise().sum();
    return {};
  }
  if (input_.cols() != grad_out.cols())
    throw std::logic_error("dense: backward() without a matching training or eval pass");
  weight_grad_.noalias() += grad_out * input_.get().transpose();
  bias_grad_ += grad_out.rowwise().sum();
  if (!need_input_grad) return {};
  return weight_.transpose() * grad_out;
}

std::vector<Parameter> Dense::parameters() {
  return {{"weight", &weight_, &weight_grad_}, {"bias", &bias_, &bias_grad_}};
}

std::string Dense::describe() const {
  return "dense(" + std::to_string(weight_.cols()) + "," + std::to_string(weight_.rows()) + ")";
}

}  // namespace svc::nn
