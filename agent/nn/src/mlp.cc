#include "svc/nn/mlp.h"

#include <stdexcept>

#include "svc/nn/dense.h"
#include "svc/nn/relu.h"
#include "svc/nn/split_dense.h"

namespace svc::nn {

namespace {

// The hidden layers after the first `n` units of `net`, and the output layer.
Sequential& finish(Sequential& net, int n, const std::vector<int>& hidden, int outputs, Rng& rng,
                   double output_gain) {
  for (int h : hidden) {
    net.add<Dense>(n, h, Init::kHeNormal, rng);
    net.add<ReLU>();
    n = h;
  }
  auto& out = net.add<Dense>(n, outputs, Init::kGlorotUniform, rng);
  out.weight() *= static_cast<Scalar>(output_gain);
  return net;
}

}  // namespace

Sequential make_mlp(int inputs, const std::vector<int>& hidden, int outputs, Rng& rng,
                    double output_gain) {
  Sequential net(inputs);
  finish(net, inputs, hidden, outputs, rng, output_gain);
  return net;
}

Sequential make_split_mlp(int inputs, int split, int first_a, int first_b,
                          const std::vector<int>& hidden, int outputs, Rng& rng,
                          double output_gain) {
  if (split < 1 || split >= inputs)
    throw std::invalid_argument("make_split_mlp: the split must leave inputs on both sides");
  Sequential net(inputs);
  net.add<SplitDense>(split, first_a, inputs - split, first_b, Init::kHeNormal, rng);
  net.add<ReLU>();
  finish(net, first_a + first_b, hidden, outputs, rng, output_gain);
  return net;
}

}  // namespace svc::nn
