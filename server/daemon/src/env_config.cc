#include "svc/daemon/env_config.h"

#include <climits>
#include <cmath>
#include <string>

#include "svc/daemon/request_error.h"
#include "svc/sim/action.h"

namespace svc::daemon {
namespace {

// uint32 on the wire, int in the simulator: a value past INT_MAX must stay out of range
// rather than wrap into it.
int to_int(std::uint32_t v) {
  return v > INT_MAX ? INT_MAX : static_cast<int>(v);
}

double finite(double v, const char* name) {
  if (!std::isfinite(v)) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, std::string("config.") + name,
                       std::string(name) + " must be a finite number");
  }
  return v;
}

}  // namespace

sim::Config to_sim_config(const v1::EnvConfig& in) {
  sim::Config c;
  if (in.has_height()) c.height = to_int(in.height());
  if (in.has_width()) c.width = to_int(in.width());
  if (in.has_generator()) {
    switch (in.generator()) {
      case v1::GENERATOR_UNSPECIFIED:
      case v1::GENERATOR_PAPER:
        c.generator = sim::Generator::kPaper;
        break;
      case v1::GENERATOR_ROOMS:
        c.generator = sim::Generator::kRooms;
        break;
      case v1::GENERATOR_FILE:
        c.generator = sim::Generator::kFile;
        break;
      default:
        throw RequestError(v1::Error::INVALID_ARGUMENT, "config.generator",
                           "unknown generator " + std::to_string(in.generator()) +
                               "; use GENERATOR_PAPER, GENERATOR_ROOMS or GENERATOR_FILE");
    }
  } else if (in.has_map_data()) {
    // A map sent without a generator can only mean "use this map".
    c.generator = sim::Generator::kFile;
  }
  if (in.has_map_data()) c.map_data = in.map_data();
  if (c.generator == sim::Generator::kFile && c.map_data.empty()) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "config.map_data",
                       "GENERATOR_FILE needs the map itself in map_data (PNG or text map bytes); "
                       "the server reads no files");
  }
  if (in.has_view_radius()) c.view_radius = to_int(in.view_radius());
  if (in.has_frames()) c.frames = to_int(in.frames());
  if (in.has_observation()) {
    switch (in.observation()) {
      case v1::OBSERVATION_MODE_UNSPECIFIED:
      case v1::OBSERVATION_MODE_GRAY:
        c.observation = sim::ObservationMode::kGray;
        break;
      case v1::OBSERVATION_MODE_RGB:
        c.observation = sim::ObservationMode::kRgb;
        break;
      case v1::OBSERVATION_MODE_CELLS:
        c.observation = sim::ObservationMode::kCells;
        break;
      default:
        throw RequestError(v1::Error::INVALID_ARGUMENT, "config.observation",
                           "unknown observation mode " + std::to_string(in.observation()) +
                               "; use OBSERVATION_MODE_GRAY, _RGB or _CELLS");
    }
  }
  if (in.has_max_steps()) c.max_steps = to_int(in.max_steps());
  if (in.has_collision()) {
    switch (in.collision()) {
      case v1::COLLISION_UNSPECIFIED:
      case v1::COLLISION_TERMINATE:
        c.collision = sim::Collision::kTerminate;
        break;
      case v1::COLLISION_BUMP:
        c.collision = sim::Collision::kBump;
        break;
      default:
        throw RequestError(v1::Error::INVALID_ARGUMENT, "config.collision",
                           "unknown collision " + std::to_string(in.collision()) +
                               "; use COLLISION_TERMINATE or COLLISION_BUMP");
    }
  }
#define SVC_DOUBLE_FIELD(name) \
  if (in.has_##name()) c.name = finite(in.name(), #name)
  SVC_DOUBLE_FIELD(reward_dirt);
  SVC_DOUBLE_FIELD(reward_clean);
  SVC_DOUBLE_FIELD(reward_visited);
  SVC_DOUBLE_FIELD(reward_revisit);
  SVC_DOUBLE_FIELD(reward_visited_min);
  SVC_DOUBLE_FIELD(reward_heavy_dirt);
  SVC_DOUBLE_FIELD(wall_penalty_per_dirt);
  SVC_DOUBLE_FIELD(stop_penalty_per_dirt);
  SVC_DOUBLE_FIELD(bump_penalty);
  SVC_DOUBLE_FIELD(paper_wall_below);
  SVC_DOUBLE_FIELD(paper_clean_above);
  SVC_DOUBLE_FIELD(paper_heavy_above);
#undef SVC_DOUBLE_FIELD
  if (in.has_cell_px()) c.cell_px = to_int(in.cell_px());
  return c;
}

void to_proto_config(const sim::Config& c, int height, int width, v1::EnvConfig* out) {
  out->Clear();
  out->set_height(static_cast<std::uint32_t>(height));
  out->set_width(static_cast<std::uint32_t>(width));
  switch (c.generator) {
    case sim::Generator::kPaper:
      out->set_generator(v1::GENERATOR_PAPER);
      break;
    case sim::Generator::kRooms:
      out->set_generator(v1::GENERATOR_ROOMS);
      break;
    case sim::Generator::kFile:
      out->set_generator(v1::GENERATOR_FILE);
      break;
  }
  out->set_view_radius(static_cast<std::uint32_t>(c.view_radius));
  out->set_frames(static_cast<std::uint32_t>(c.frames));
  switch (c.observation) {
    case sim::ObservationMode::kGray:
      out->set_observation(v1::OBSERVATION_MODE_GRAY);
      break;
    case sim::ObservationMode::kRgb:
      out->set_observation(v1::OBSERVATION_MODE_RGB);
      break;
    case sim::ObservationMode::kCells:
      out->set_observation(v1::OBSERVATION_MODE_CELLS);
      break;
  }
  out->set_max_steps(static_cast<std::uint32_t>(c.max_steps));
  out->set_collision(c.collision == sim::Collision::kBump ? v1::COLLISION_BUMP
                                                          : v1::COLLISION_TERMINATE);
  out->set_reward_dirt(c.reward_dirt);
  out->set_reward_clean(c.reward_clean);
  out->set_reward_visited(c.reward_visited);
  out->set_reward_revisit(c.reward_revisit);
  out->set_reward_visited_min(c.reward_visited_min);
  out->set_reward_heavy_dirt(c.reward_heavy_dirt);
  out->set_wall_penalty_per_dirt(c.wall_penalty_per_dirt);
  out->set_stop_penalty_per_dirt(c.stop_penalty_per_dirt);
  out->set_bump_penalty(c.bump_penalty);
  out->set_cell_px(static_cast<std::uint32_t>(c.cell_px));
  out->set_paper_wall_below(c.paper_wall_below);
  out->set_paper_clean_above(c.paper_clean_above);
  out->set_paper_heavy_above(c.paper_heavy_above);
}

sim::Autoreset to_sim_autoreset(v1::AutoresetMode mode) {
  switch (mode) {
    case v1::AUTORESET_MODE_UNSPECIFIED:
    case v1::AUTORESET_MODE_NEXT_STEP:
      return sim::Autoreset::kNextStep;
    case v1::AUTORESET_MODE_SAME_STEP:
      return sim::Autoreset::kSameStep;
    case v1::AUTORESET_MODE_DISABLED:
      return sim::Autoreset::kDisabled;
    default:
      throw RequestError(v1::Error::INVALID_ARGUMENT, "autoreset",
                         "unknown autoreset mode " + std::to_string(mode) +
                             "; use AUTORESET_MODE_NEXT_STEP, _SAME_STEP or _DISABLED");
  }
}

v1::AutoresetMode to_proto_autoreset(sim::Autoreset mode) {
  switch (mode) {
    case sim::Autoreset::kNextStep:
      return v1::AUTORESET_MODE_NEXT_STEP;
    case sim::Autoreset::kSameStep:
      return v1::AUTORESET_MODE_SAME_STEP;
    case sim::Autoreset::kDisabled:
      return v1::AUTORESET_MODE_DISABLED;
  }
  return v1::AUTORESET_MODE_NEXT_STEP;
}

void fill_spec(const sim::VectorEnv& env, int height, int width, v1::EnvSpec* out) {
  out->Clear();
  const sim::Config& c = env.config();
  for (int d : c.observation_shape()) out->add_observation_shape(static_cast<std::uint32_t>(d));
  out->set_observation_dtype(v1::DTYPE_UINT8);
  out->set_observation_low(0);
  out->set_observation_high(static_cast<std::uint32_t>(c.observation_high()));
  out->set_num_actions(sim::kNumActions);
  for (std::string_view name : sim::kActionNames) out->add_action_names(std::string(name));
  out->set_reward_min(env.env(0).reward_min());
  out->set_reward_max(env.env(0).reward_max());
  out->set_max_steps(static_cast<std::uint32_t>(c.max_steps));
  out->set_num_copies(static_cast<std::uint32_t>(env.size()));
  out->set_autoreset(to_proto_autoreset(env.autoreset()));
  to_proto_config(c, height, width, out->mutable_config());
  out->set_seed(env.seed());
}

}  // namespace svc::daemon
