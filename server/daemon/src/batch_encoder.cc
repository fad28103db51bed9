#include "svc/daemon/batch_encoder.h"

#include <cstring>
#include <functional>

namespace svc::daemon {
namespace {

template <typename T>
T* sized(google::protobuf::RepeatedField<T>* field, int n) {
  field->Resize(n, T{});
  return field->mutable_data();
}

}  // namespace

// Every metric of svc.proto from the EpisodeStats member of the same name, a counter or a
// method computing it: a metric the simulator does not provide is a compile error here.
void InfoColumns::put(const sim::EpisodeStats& s, int at) const {
#define SVC_DAEMON_PUT_METRIC(field, spec_name, type) \
  field[at] = static_cast<type>(std::invoke(&sim::EpisodeStats::field, s));
  SVC_V1_METRICS(SVC_DAEMON_PUT_METRIC)
#undef SVC_DAEMON_PUT_METRIC
}

InfoColumns size_infos(int n, v1::Infos* infos) {
  InfoColumns columns{};
#define SVC_DAEMON_SIZE_METRIC(field, spec_name, type) \
  columns.field = sized(infos->mutable_##field(), n);
  SVC_V1_METRICS(SVC_DAEMON_SIZE_METRIC)
#undef SVC_DAEMON_SIZE_METRIC
  return columns;
}

BatchColumns prepare_batch(const sim::VectorEnv& env, v1::Batch* out, bool observations) {
  const int n = env.size();
  out->set_num_copies(static_cast<std::uint32_t>(n));
  std::string* obs = out->mutable_observations();
  // Same size as last time for a warm handle: resize is then a no-op, not a fill.
  obs->resize(observations ? static_cast<std::size_t>(n) * env.observation_size() : 0);
  return {observations ? reinterpret_cast<std::uint8_t*>(obs->data()) : nullptr,
          sized(out->mutable_rewards(), n), sized(out->mutable_terminated(), n),
          sized(out->mutable_truncated(), n), size_infos(n, out->mutable_infos())};
}

void encode_range(const sim::VectorEnv& env, int begin, int end, const BatchColumns& out) {
  if (begin >= end) return;
  const std::size_t obs = env.observation_size();
  if (out.observations) {
    std::memcpy(out.observations + begin * obs, env.observations().data() + begin * obs,
                (end - begin) * obs);
  }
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

void encode_batch(const sim::VectorEnv& env, v1::Batch* out, bool observations) {
  const BatchColumns columns = prepare_batch(env, out, observations);
  encode_range(env, 0, env.size(), columns);
  encode_finals(env, out);
}

}  // namespace svc::daemon
