// Writes a VectorEnv's last results into a protocol Batch, structure-of-arrays. The Batch is
// sized once (`prepare_batch`, which hands back raw column pointers) and then filled copy
// range by copy range (`encode_range`), so worker threads can fill disjoint ranges of the
// same message without touching the message object itself; a reused message keeps its
// buffers, so a warm step allocates nothing.
#pragma once

#include <cstdint>

#include "svc/sim/vector_env.h"
#include "svc/v1/svc.pb.h"
#include "svc/v1/vocabulary.h"

namespace svc::daemon {

// The per-copy columns of one Infos message, sized: one pointer per metric of svc.proto.
struct InfoColumns {
#define SVC_DAEMON_INFO_COLUMN(field, spec_name, type) type* field;
  SVC_V1_METRICS(SVC_DAEMON_INFO_COLUMN)
#undef SVC_DAEMON_INFO_COLUMN

  void put(const sim::EpisodeStats& stats, int at) const;
};

InfoColumns size_infos(int n, v1::Infos* infos);

struct BatchColumns {
  // Where encode_range() copies the observations (the Batch's, or a reply's buffer); nullptr:
  // they are not copied.
  std::uint8_t* observations;
  float* rewards;
  bool *terminated, *truncated;
  InfoColumns infos;
};

// Sizes every per-copy field of `out` to env.size() entries. Without `observations` the
// Batch's observations stay empty: a Reply writes them from the simulator's buffer instead.
BatchColumns prepare_batch(const sim::VectorEnv& env, v1::Batch* out, bool observations = true);

// Copies results [begin, end) of `env` into the columns of a prepared Batch.
void encode_range(const sim::VectorEnv& env, int begin, int end, const BatchColumns& out);

// The same-step mode's final observations and infos (empties them otherwise).
void encode_finals(const sim::VectorEnv& env, v1::Batch* out);

// prepare + encode everything + finals, on the calling thread.
void encode_batch(const sim::VectorEnv& env, v1::Batch* out, bool observations = true);

}  // namespace svc::daemon
