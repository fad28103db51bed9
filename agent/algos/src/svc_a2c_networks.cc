#include "svc/agent/svc_a2c_networks.h"

#include "svc/nn/dense.h"
#include "svc/nn/dropout.h"
#include "svc/nn/relu.h"
#include "svc/nn/sigmoid.h"
#include "svc/nn/softmax.h"

namespace svc::agent {
namespace {

// The state branch the actor and the critic share in shape (not in weights).
void add_state_layers(nn::Sequential& net, const SvcA2cArchitecture& arch, nn::Rng& rng,
                      std::uint64_t dropout_seed) {
  if (arch.dropout > 0) net.add<nn::Dropout>(arch.dropout, dropout_seed);
  net.add<nn::Dense>(arch.inputs, arch.hidden1, nn::Init::kHeNormal, rng);
  net.add<nn::ReLU>();
  if (arch.dropout > 0) net.add<nn::Dropout>(arch.dropout, dropout_seed + 1);
  net.add<nn::Dense>(arch.hidden1, arch.hidden2, nn::Init::kHeNormal, rng);
  net.add<nn::ReLU>();
}

}  // namespace

nn::Sequential make_svc_a2c_actor(const SvcA2cArchitecture& arch, nn::Rng& rng,
                                  std::uint64_t dropout_seed) {
  nn::Sequential net(arch.inputs);
  add_state_layers(net, arch, rng, dropout_seed);
  net.add<nn::Dense>(arch.hidden2, arch.actions, nn::Init::kGlorotUniform, rng);
  net.add<nn::Softmax>();
  return net;
}

SvcA2cCritic::SvcA2cCritic(const SvcA2cArchitecture& arch, nn::Rng& rng, std::uint64_t dropout_seed)
    : state_branch_(arch.inputs), action_branch_(arch.actions), head_(arch.hidden2) {
  add_state_layers(state_branch_, arch, rng, dropout_seed);
  action_branch_.add<nn::Dense>(arch.actions, arch.hidden2, nn::Init::kGlorotUniform, rng);
  action_branch_.add<nn::Sigmoid>();
  head_.add<nn::Dense>(arch.hidden2, arch.actions, nn::Init::kGlorotUniform, rng);
}

template <class States>
nn::Matrix SvcA2cCritic::forward(const States& states, const nn::Matrix& probabilities,
                                 nn::Mode mode) {
  probabilities_ = probabilities;
  nn::Matrix merged =
      state_branch_.forward(states, mode) + action_branch_.forward(probabilities, mode);
  q_ = head_.forward(merged, mode);
  return (q_.array() * probabilities.array()).colwise().sum().matrix();
}

template <class States>
nn::Matrix SvcA2cCritic::vertex_values(const States& states, nn::Mode mode) {
  const Eigen::Index n = states.cols(), actions = head_.output_size();
  const nn::Matrix s = state_branch_.forward(states, mode);
  const nn::Matrix e = action_branch_.forward(nn::Matrix::Identity(actions, actions), mode);
  nn::Matrix merged(s.rows(), actions * n);
  for (Eigen::Index a = 0; a < actions; ++a) merged.middleCols(a * n, n) = s.colwise() + e.col(a);
  const nn::Matrix q = head_.forward(merged, mode);
  nn::Matrix values(actions, n);
  for (Eigen::Index a = 0; a < actions; ++a) values.row(a) = q.block(a, a * n, 1, n);
  return values;
}

template nn::Matrix SvcA2cCritic::forward(const nn::Matrix&, const nn::Matrix&, nn::Mode);
template nn::Matrix SvcA2cCritic::forward(const nn::SparseBatch&, const nn::Matrix&, nn::Mode);
template nn::Matrix SvcA2cCritic::vertex_values(const nn::Matrix&, nn::Mode);
template nn::Matrix SvcA2cCritic::vertex_values(const nn::SparseBatch&, nn::Mode);

nn::Matrix SvcA2cCritic::backward(const nn::Matrix& grad_value) {
  // value_i = sum_a p_ai q_ai: d/dq = p * g, d/dp (direct) = q * g.
  nn::Matrix grad_q = probabilities_.array().rowwise() * grad_value.row(0).array();
  nn::Matrix grad_p = q_.array().rowwise() * grad_value.row(0).array();
  nn::Matrix grad_merged = head_.backward(grad_q);
  state_branch_.backward(grad_merged, /*need_input_grad=*/false);
  grad_p += action_branch_.backward(grad_merged, /*need_input_grad=*/true);
  return grad_p;
}

std::vector<nn::Parameter> SvcA2cCritic::parameters() {
  std::vector<nn::Parameter> all;
  for (auto* net : {&state_branch_, &action_branch_, &head_})
    for (auto& p : net->parameters()) all.push_back(p);
  return all;
}

void SvcA2cCritic::zero_grad() {
  state_branch_.zero_grad();
  action_branch_.zero_grad();
  head_.zero_grad();
}

}  // namespace svc::agent
