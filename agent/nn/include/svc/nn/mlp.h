// A multi-layer perceptron: dense + ReLU per hidden size, then a linear output layer (the
// caller adds softmax or reads logits). He initialisation for the ReLU layers, Glorot for
// the output; `output_gain` scales the output weights (small for a policy head, so the
// first policy is near uniform).
#pragma once

#include <vector>

#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"

namespace svc::nn {

Sequential make_mlp(int inputs, const std::vector<int>& hidden, int outputs, Rng& rng,
                    double output_gain = 1.0);

// The same with a SplitDense first layer: inputs [0, split) to `first_a` units, the other
// `inputs - split` to `first_b`, both ReLU, then `hidden` and the output as above.
Sequential make_split_mlp(int inputs, int split, int first_a, int first_b,
                          const std::vector<int>& hidden, int outputs, Rng& rng,
                          double output_gain = 1.0);

}  // namespace svc::nn
