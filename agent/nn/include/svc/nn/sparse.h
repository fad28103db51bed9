// A batch of sparse inputs, one column per sample, in compressed-column form. The agents'
// inputs are mostly one-hot cell kinds: a 605-input frame has 120 ones, so the first layer
// can add 120 weight columns instead of multiplying 605 (Dense::forward of a SparseBatch).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/nn/scalar.h"

namespace svc::nn {

class SparseBatch {
 public:
  explicit SparseBatch(int rows = 0) : rows_(rows) {}

  // Empties the batch, keeping its buffers; the inputs have `rows` entries.
  void clear(int rows);
  // Entry `row` of the column being built is `value` (no other entry of it may be `row`).
  void add(int row, Scalar value = Scalar(1)) {
    indices_.push_back(row);
    values_.push_back(value);
  }
  // Closes the column being built; the next add() starts another.
  void end_column() { offsets_.push_back(static_cast<int>(indices_.size())); }
  // Appends the columns of `other` (same rows).
  void append(const SparseBatch& other);
  // A batch of the columns `columns` of this one, in that order (repeats allowed): a
  // minibatch of a rollout. Throws std::out_of_range for a column outside [0, cols()).
  SparseBatch gather(std::span<const int> columns) const;

  int rows() const { return rows_; }
  int cols() const { return static_cast<int>(offsets_.size()) - 1; }
  std::size_t nonzeros() const { return indices_.size(); }
  // The entries of column j: [begin(j), end(j)) into indices() and values().
  int begin(int j) const { return offsets_[static_cast<std::size_t>(j)]; }
  int end(int j) const { return offsets_[static_cast<std::size_t>(j) + 1]; }
  const std::vector<int>& indices() const { return indices_; }
  const std::vector<Scalar>& values() const { return values_; }

  Matrix to_dense() const;

 private:
  int rows_;
  std::vector<int> offsets_{0};
  std::vector<int> indices_;
  std::vector<Scalar> values_;
};

}  // namespace svc::nn
