#include "svc/nn/split_dense.h"

#include <stdexcept>

namespace svc::nn {

SplitDense::SplitDense(int inputs_a, int outputs_a, int inputs_b, int outputs_b, Init init,
                       Rng& rng)
    : inputs_a_(inputs_a),
      outputs_a_(outputs_a),
      outputs_b_(outputs_b),
      a_(inputs_a, outputs_a, init, rng),
      b_(inputs_b, outputs_b, init, rng) {}

Matrix SplitDense::forward(const Matrix& x, Mode mode) {
  const Eigen::Index inputs_b = x.rows() - inputs_a_;
  Matrix y(outputs_a_ + outputs_b_, x.cols());
  y.topRows(outputs_a_) = a_.forward(x.topRows(inputs_a_), mode);
  y.bottomRows(outputs_b_) = b_.forward(x.bottomRows(inputs_b), mode);
  return y;
}

Matrix SplitDense::forward(const SparseBatch& x, Mode mode) {
  part_a_.clear(inputs_a_);
  part_b_.clear(x.rows() - inputs_a_);
  const auto& idx = x.indices();
  const auto& val = x.values();
  for (int j = 0; j < x.cols(); ++j) {
    for (int k = x.begin(j); k < x.end(j); ++k) {
      if (idx[k] < inputs_a_)
        part_a_.add(idx[k], val[k]);
      else
        part_b_.add(idx[k] - inputs_a_, val[k]);
    }
    part_a_.end_column();
    part_b_.end_column();
  }
  Matrix y(outputs_a_ + outputs_b_, x.cols());
  y.topRows(outputs_a_) = a_.forward(part_a_, mode);
  y.bottomRows(outputs_b_) = b_.forward(part_b_, mode);
  return y;
}

Matrix SplitDense::backward(const Matrix& grad_out, bool need_input_grad) {
  if (need_input_grad) throw std::logic_error("split dense: no input gradient (a first layer)");
  a_.backward(grad_out.topRows(outputs_a_), false);
  b_.backward(grad_out.bottomRows(outputs_b_), false);
  return {};
}

std::vector<Parameter> SplitDense::parameters() {
  std::vector<Parameter> all;
  for (auto [prefix, layer] : {std::pair{"a.", &a_}, std::pair{"b.", &b_}})
    for (auto p : layer->parameters()) {
      p.name = prefix + p.name;
      all.push_back(p);
    }
  return all;
}

std::string SplitDense::describe() const {
  return "split(" + a_.describe() + "," + b_.describe() + ")";
}

}  // namespace svc::nn
