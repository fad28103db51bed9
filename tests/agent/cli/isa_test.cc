// Training does not depend on the CPU. The same svc-agent binary trains with the same seed and
// settings natively and under qemu-x86_64 -cpu Haswell - another CPU model, with other cache
// sizes, no AVX-512 and the oldest CPU that x86-64-v3 (the agents' default level) promises -
// against the same server, and both runs must end with the same weights, optimiser state and
// generators, and evaluate to the same per-episode CSV. They differed from the first update
// on before three changes (agent/CMakeLists.txt): a fixed instruction-set level instead of
// -march=native; EIGEN_FAST_MATH=0, since Eigen's fast float square root is the CPU's
// approximate vrsqrtps, whose bits differ between AMD, Intel and qemu; and Eigen's product
// blocking fixed instead of sized from the running CPU's caches (svc/nn/product_blocking.h).
#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agent_process.h"
#include "server_fixture.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/checkpoint.h"

using namespace svc::agent;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("svc_isa_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Everything a checkpoint holds but the wall-clock seconds the training took.
svc::checkpoint::v1::Checkpoint learned_state(const std::string& path) {
  svc::checkpoint::v1::Checkpoint c = svc::nn::CheckpointReader(path).message();
  c.mutable_run()->clear_seconds();
  return c;
}

// Trains and evaluates `algo`, run by `launcher` (empty: natively); returns the evaluation
// CSV's path and leaves the checkpoint at `tag`.ckpt.
std::string train_and_evaluate(const std::string& endpoint, const std::string& algo,
                               const std::vector<std::string>& params,
                               const std::vector<std::string>& launcher, const std::string& tag) {
  const std::vector<std::string> world = {"--connect",   endpoint, "--height",    "12",
                                          "--width",     "12",     "--max-steps", "200",
                                          "--collision", "bump",   "--envs",      "16"};
  std::vector<std::string> train = {"train",       "--algo",           algo,  "--steps",
                                    "4096",        "--seed",           "7",   "--save",
                                    tag + ".ckpt", "--progress-every", "1000"};
  train.insert(train.end(), world.begin(), world.end());
  for (const auto& p : params) train.insert(train.end(), {"--param", p});
  {
    test::AgentProcess run(launcher, train);
    const auto code = run.wait(600s);
    INFO(run.output());
    REQUIRE(code == 0);
  }
  std::vector<std::string> eval = {"eval",   "--algo",     algo, "--load", tag + ".ckpt", "--seed",
                                   "900000", "--episodes", "16", "--csv",  tag + ".csv"};
  eval.insert(eval.end(), world.begin(), world.end());
  test::AgentProcess run(launcher, eval);
  const auto code = run.wait(600s);
  INFO(run.output());
  REQUIRE(code == 0);
  return tag + ".csv";
}

}  // namespace

TEST_CASE("A training learns the same weights on another CPU (native and qemu -cpu Haswell)",
          "[isa]") {
#ifndef SVC_QEMU_X86_64
  WARN("qemu-x86_64 not found (Debian package qemu-user): the emulated-CPU comparison is skipped");
#else
  test::LocalServer server;
  // a2c's RMSprop and ppo's Adam take square roots; ppo's one minibatch of 2048 samples (128
  // steps of 16 copies) is the inner dimension of its weight gradients' products, which
  // Eigen blocks by 416 on this machine's caches and by 264 on the emulated Haswell's.
  const std::vector<std::pair<std::string, std::vector<std::string> > > learners = {
      {"a2c", {"n_steps=16"}}, {"ppo", {"n_steps=128", "minibatches=1", "epochs=2"}}};
  for (const auto& [algo, params] : learners) {
    DYNAMIC_SECTION(algo) {
      const std::string native = temp_path(algo + "_native"),
                        emulated = temp_path(algo + "_haswell");
      const std::string native_csv =
          train_and_evaluate(server.process.endpoint(), algo, params, {}, native);
      const std::string emulated_csv = train_and_evaluate(
          server.process.endpoint(), algo, params, {SVC_QEMU_X86_64, "-cpu", "Haswell"}, emulated);
      const auto a = learned_state(native + ".ckpt"), b = learned_state(emulated + ".ckpt");
      REQUIRE(a.networks_size() > 0);
      REQUIRE(a.run().steps() == 4096);
      CHECK(google::protobuf::util::MessageDifferencer::Equals(a, b));
      const std::string csv = read_file(native_csv);
      REQUIRE(csv.find('\n') != std::string::npos);
      CHECK(csv == read_file(emulated_csv));
      for (const auto& f : {native + ".ckpt", emulated + ".ckpt", native_csv, emulated_csv})
        fs::remove(f);
    }
  }
#endif
}
