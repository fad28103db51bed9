#include "svc/daemon/batch_encoder.h"

#include <cstring>

namespace svc::daemon {
namespace {

template <typename T>
T* sized(google::protobuf::RepeatedField<T>* field, int n) {
  field->Resize(n, T{});
  return field->mutable_data();
}

}  // namespace

void InfoColumns::put(const sim::EpisodeStats& s, int at) const {
  cleaned[at] = s.cleaned;
  dirt_left[at] = s.dirt_left;
  initial_dirt[at] = s.initial_dirt;
  steps[at] = s.steps;
  dirt_cleaned[at] = s.dirt_cleaned();
  efficiency[at] = s.efficiency();
  wasted_moves[at] = s.wasted_moves;
  heavy_entries[at] = s.heavy_entries;
  collisions[at] = s.collisions;
  coverage[at] = s.coverage();
  episode_return[at] = s.episode_return;
}

InfoColumns size_infos(int n, v1::Infos* infos) {
  return {sized(infos->mutable_cleaned(), n),       sized(infos->mutable_dirt_left(), n),
          sized(infos->mutable_initial_dirt(), n),  sized(infos->mutable_steps(), n),
          sized(infos->mutable_dirt_cleaned(), n),  sized(infos->mutable_efficiency(), n),
          sized(infos->mutable_wasted_moves(), n),  sized(infos->mutable_heavy_entries(), n),
          sized(infos->mutable_collisions(), n),    sized(infos->mutable_coverage(), n),
          sized(infos->mutable_episode_return(), n)};
}

BatchColumns prepare_batch(const sim::VectorEnv& env, v1::Batch* out) {
  const int n = env.size();
  out->set_num_copies(static_cast<std::uint32_t>(n));
  std::string* obs = out->mutable_observations();
  // Same size as last time for a warm handle: resize is then a no-op, not a fill.
  obs->resize(static_cast<std::size_t>(n) * env.observation_size());
  return {reinterpret_cast<std::uint8_t*>(obs->data()), sized(out->mutable_rewards(), n),
          sized(out->mutable_terminated(), n), sized(out->mutable_truncated(), n),
          size_infos(n, out->mutable_infos())};
}

void encode_range(const sim::VectorEnv& env, int begin, int end, const BatchColumns& out) {
  if (begin >= end) return;
  const std::size_t obs = env.observation_size();
  std::memcpy(out.observations + begin * obs, env.observations().data() + begin * obs,
              (end - begin) * obs);
  std::memcpy(out.rewards + begin, env.rewards().data() + begin, (end - begin) * sizeof(float));
  const auto terminated = env.terminated();
  const auto truncated = env.truncated();
  const auto infos = env.infos();
  for (int i = begin; i < end; ++i) {
    out.terminated[i] = terminated[i] != 0;
    out.truncated[i] = truncated[i] != 0;
    out.infos.put(infos[i], i);
  }
}

void encode_finals(const sim::VectorEnv& env, v1::Batch* out) {
  out->clear_final_copies();
  out->mutable_final_observations()->clear();
  if (env.autoreset() != sim::Autoreset::kSameStep) {
    out->clear_final_infos();
    return;
  }
  const std::vector<int> finals = env.final_copies();
  const int k = static_cast<int>(finals.size());
  const std::size_t obs = env.observation_size();
  std::string* final_obs = out->mutable_final_observations();
  final_obs->resize(k * obs);
  const InfoColumns final_infos = size_infos(k, out->mutable_final_infos());
  for (int j = 0; j < k; ++j) {
    out->add_final_copies(static_cast<std::uint32_t>(finals[j]));
    std::memcpy(final_obs->data() + j * obs, env.final_observation(finals[j]).data(), obs);
    final_infos.put(env.final_info(finals[j]), j);
  }
}

void encode_batch(const sim::VectorEnv& env, v1::Batch* out) {
  const BatchColumns columns = prepare_batch(env, out);
  encode_range(env, 0, env.size(), columns);
  encode_finals(env, out);
}

}  // namespace svc::daemon
