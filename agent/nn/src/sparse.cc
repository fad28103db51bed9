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

Matrix SparseBatch::to_dense() const {
  Matrix x = Matrix::Zero(rows_, cols());
  for (int j = 0; j < cols(); ++j)
    for (int k = begin(j); k < end(j); ++k) x(indices_[k], j) += values_[k];
  return x;
}

}  // namespace svc::nn
