#include "svc/nn/sparse.h"

#include <stdexcept>

namespace svc::nn {

void SparseBatch::clear(int rows) {
  rows_ = rows;
  offsets_.assign(1, 0);
  indices_.clear();
  values_.clear();
}

void SparseBatch::append(const SparseBatch& other) {
  if (other.rows_ != rows_) throw std::invalid_argument("SparseBatch::append: rows differ");
  const int base = static_cast<int>(indices_.size());
  indices_.insert(indices_.end(), other.indices_.begin(), other.indices_.end());
  values_.insert(values_.end(), other.values_.begin(), other.values_.end());
  for (std::size_t j = 1; j < other.offsets_.size(); ++j)
    offsets_.push_back(base + other.offsets_[j]);
}

SparseBatch SparseBatch::gather(std::span<const int> columns) const {
  SparseBatch out(rows_);
  std::size_t entries = 0;
  for (const int j : columns) {
    if (j < 0 || j >= cols()) throw std::out_of_range("SparseBatch::gather: column out of range");
    entries += static_cast<std::size_t>(end(j) - begin(j));
  }
  out.indices_.reserve(entries);
  out.values_.reserve(entries);
  out.offsets_.reserve(columns.size() + 1);
  for (const int j : columns) {
    out.indices_.insert(out.indices_.end(), indices_.begin() + begin(j), indices_.begin() + end(j));
    out.values_.insert(out.values_.end(), values_.begin() + begin(j), values_.begin() + end(j));
    out.offsets_.push_back(static_cast<int>(out.indices_.size()));
  }
  return out;
}

Matrix SparseBatch::to_dense() const {
  Matrix x = Matrix::Zero(rows_, cols());
  for (int j = 0; j < cols(); ++j)
    for (int k = begin(j); k < end(j); ++k) x(indices_[k], j) += values_[k];
  return x;
}

}  // namespace svc::nn
