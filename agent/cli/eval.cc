#include <algorithm>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "film.h"
#include "run.h"
#include "run_setup.h"
#include "summary.h"
#include "svc/client/remote_vector_env.h"

namespace svc::agent {
namespace {

// The clients and the vector handle spread over them.
struct Connection {
  std::vector<std::unique_ptr<Client>> clients;
  std::unique_ptr<RemoteVectorEnv> env;

  explicit Connection(const RunOptions& o) {
    if (o.connect.empty()) throw std::invalid_argument("no server to connect to (--connect)");
    if (o.envs < 1) throw std::invalid_argument("--envs must be at least 1");
    std::vector<Client*> raw;
    for (const auto& endpoint : o.connect) {
      clients.push_back(std::make_unique<Client>(endpoint, client_options(o)));
      raw.push_back(clients.back().get());
    }
    // Same-step autoreset: an ended copy's last observation arrives beside the new first one.
    env = std::make_unique<RemoteVectorEnv>(raw, o.config, o.envs, o.seed,
                                            v1::AUTORESET_MODE_SAME_STEP);
  }
};

// The "actions:" line of an evaluation.
std::string describe(const ActionChoice& c) {
  if (c.most_likely) return "the most likely (--deterministic)";
  if (c.temperature == 1.0) return "sampled";
  char text[64];
  std::snprintf(text, sizeof text, "sampled at temperature %g", c.temperature);
  return text;
}

}  // namespace

std::vector<EpisodeResult> run_eval(const RunOptions& o, std::ostream& out) {
  if (o.episodes < 1) throw std::invalid_argument("--episodes must be at least 1");
  check_writable(o.csv, "--csv");
  check_writable(o.record, "--record");
  RunOptions eo = o;
  eo.envs = std::min(o.envs, o.episodes);
  Connection c(eo);
  const auto reader = read_checkpoint(o.load);
  auto agent = make_agent(eo, c.env->spec(), c.env->num_copies(), reader.get());
  if (agent->learns() && o.load.empty())
    out << "note: evaluating an untrained " << o.algo << " (no --load)\n";
  agent->set_action_choice(o.choice);
  if (agent->learns()) out << "actions: " << describe(o.choice) << "\n";
  const auto results = evaluate(*agent, *c.env, o.episodes, o.seed);
  if (!o.csv.empty()) write_episode_csv(o.csv, o.algo, results);
  print_summary(out, o.algo, results);
  if (!o.record.empty()) record_episode(o, out);
  return results;
}

}  // namespace svc::agent
