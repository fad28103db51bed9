#include "run_setup.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "training_checkpoint.h"

namespace svc::agent {

ClientOptions client_options(const RunOptions& o, const std::string& role) {
  if (!(o.deadline_s > 0)) throw std::invalid_argument("--deadline must be positive");
  ClientOptions co;
  co.client_name = "svc-agent " + o.algo + role;
  co.deadline = std::chrono::milliseconds(static_cast<std::int64_t>(o.deadline_s * 1000));
  return co;
}

std::unique_ptr<Agent> make_agent(const RunOptions& o, const v1::EnvSpec& spec, int copies,
                                  const nn::CheckpointReader* reader, Parameters* used) {
  AgentOptions ao;
  ao.spec = spec;
  ao.num_copies = copies;
  ao.seed = o.seed;
  if (reader) {
    const std::string& algo = reader->get("algorithm");
    if (algo != o.algo)
      throw nn::CheckpointError(reader->path() + ": checkpoint of algorithm '" + algo + "', not '" +
                                o.algo + "'");
    if (reader->get("observation_shape") != shape_text(spec))
      throw nn::CheckpointError(reader->path() + ": checkpoint for observations " +
                                reader->get("observation_shape") + ", the environment gives " +
                                shape_text(spec));
    // The checkpoint's parameters (its architecture among them), then the command line's.
    ao.parameters = Parameters::parse(reader->get("parameters"));
    for (const auto& [k, v] : o.parameters.given()) ao.parameters.set(k, v);
  } else {
    ao.parameters = o.parameters;
  }
  auto agent = default_registry().make(o.algo, ao);
  if (reader) agent->load(*reader);
  if (used) *used = ao.parameters;
  return agent;
}

void check_writable(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw std::invalid_argument(flag + " " + path + ": is a directory, not a file");
  if (fs::exists(p, ec) && !fs::is_regular_file(p, ec)) {  // /dev/stdout, a pipe: written in place
    if (::access(path.c_str(), W_OK) != 0)
      throw std::invalid_argument(flag + " " + path + ": cannot write to it");
    return;
  }
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(flag + " " + path + ": no directory " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(flag + " " + path + ": cannot write in " + dir.string());
}

std::unique_ptr<nn::CheckpointReader> read_checkpoint(const std::string& path) {
  return path.empty() ? nullptr : std::make_unique<nn::CheckpointReader>(path);
}

}  // namespace svc::agent
