// Fully connected layer: y = W x + b for every column x of the batch.
#pragma once

#include "svc/nn/init.h"
#include "svc/nn/layer.h"
#include "svc/nn/saved_batch.h"

namespace svc::nn {

class Dense : public Layer {
 public:
  Dense(int inputs, int outputs, Init init, Rng& rng);

  Matrix forward(const Matrix& x, Mode mode) override;
  // W x + b over the stored entries only; backward() then adds to the touched weight
  // columns only and gives no input gradient (a sparse input is data, not a layer's output).
  Matrix forward(const SparseBatch& x, Mode mode) override;
  // The output of columns [first, first + count) of `x` as forward() gives it, keeping
  // nothing: each column is summed on its own, so its bits do not depend on the batch. A
  // learner computes a rollout's first layer step by step while the server steps, then
  // trains on the whole (Sequential::forward_rest).
  Matrix forward_columns(const SparseBatch& x, int first, int count) const;
  // What backward() needs of the sparse input `x`, as forward(x, mode) keeps it (nothing in
  // kInference).
  void keep_for_backward(const SparseBatch& x, Mode mode);
  // The same of a dense input.
  void keep_for_backward(const Matrix& x, Mode mode) override;
  // On dense input Eigen's product works on panels of 4 columns, each output column summed
  // in the same order in any batch split at a multiple of 4; a product this small
  // (rows + inner + columns < 20, EIGEN_GEMM_TO_COEFFBASED_THRESHOLD) takes another path.
  bool column_wise(int columns) const override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::vector<Parameter> parameters() override;
  std::string describe() const override;
  int output_size(int) const override { return static_cast<int>(weight_.rows()); }

  Matrix& weight() { return weight_; }
  Matrix& bias() { return bias_; }

 private:
  // A sparse input of the wrong size, columns outside it or an entry of columns [first,
  // first + count) out of range: std::invalid_argument / std::out_of_range.
  void check_sparse(const SparseBatch& x, int first, int count) const;
  // keep_for_backward() of a checked input.
  void index_rows(const SparseBatch& x, Mode mode);

  Matrix weight_, bias_;  // outputs x inputs, outputs x 1
  Matrix weight_grad_, bias_grad_;
  SavedBatch input_;
  // The last sparse input by input row (compressed rows): the samples and values of row r
  // are at [row_start_[r], row_start_[r + 1]). Visiting each weight column once for the whole
  // batch keeps it in cache, where a sample-by-sample walk would fetch it for every sample.
  std::vector<int> row_start_, row_samples_;
  std::vector<Scalar> row_values_;
  bool input_is_sparse_ = false;
};

}  // namespace svc::nn
