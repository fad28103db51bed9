#include "svc/nn/mlp.h"

#include "svc/nn/dense.h"
#include "svc/nn/relu.h"

namespace svc::nn {

Sequential make_mlp(int inputs, const std::vector<int>& hidden, int outputs, Rng& rng,
                    double output_gain) {
  Sequential net(inputs);
  int n = inputs;
  for (int h : hidden) {
    net.add<Dense>(n, h, Init::kHeNormal, rng);
    net.add<ReLU>();
    n = h;
  }
  auto& out = net.add<Dense>(n, outputs, Init::kGlorotUniform, rng);
  out.weight() *= static_cast<Scalar>(output_gain);
  return net;
}

}  // namespace svc::nn
