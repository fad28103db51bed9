// A copy of a batch that a layer keeps from forward() for backward(). Its buffer only
// grows: the agents alternate batch sizes (acting on N copies, training on n_steps x N), and
// a Matrix member would be freed and allocated - and its fresh pages written cold - at every
// change of size.
#pragma once

#include <vector>

#include "svc/nn/scalar.h"

namespace svc::nn {

class SavedBatch {
 public:
  void save(const Matrix& x) {
    const auto n = static_cast<std::size_t>(x.size());
    if (buffer_.size() < n) buffer_.resize(n);
    std::copy(x.data(), x.data() + n, buffer_.data());
    rows_ = x.rows();
    cols_ = x.cols();
  }
  void clear() { rows_ = cols_ = 0; }
  Eigen::Index cols() const { return cols_; }
  Eigen::Map<const Matrix> get() const { return {buffer_.data(), rows_, cols_}; }

 private:
  std::vector<Scalar> buffer_;
  Eigen::Index rows_ = 0, cols_ = 0;
};

}  // namespace svc::nn
