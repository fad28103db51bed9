// nn_bench: the network library's first layer on the agents' sparse one-hot input - the
// product most of a learner's time goes to - forward (inference and training) and backward,
// per sample, for the batch sizes the agents use: 16 (acting on 16 copies), 128 and 256
// (training batches). Inputs are 605 one-hot cell kinds with 120 ones, as a 11 x 11 window.
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which other programs sharing
// the machine disturb less than wall time. Prints one line per case, then one JSON object.
//
//   nn_bench [--seconds S]
#include <time.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "json_line.h"
#include "svc/nn/dense.h"
#include "svc/nn/rng.h"
#include "svc/nn/sparse.h"

using namespace svc::nn;

namespace {

// `batch` columns of a 121-cell window, one of five kinds per cell but the centre.
SparseBatch window_batch(int batch, Rng& rng) {
  SparseBatch x(605);
  for (int j = 0; j < batch; ++j) {
    for (int cell = 0; cell < 121; ++cell)
      if (cell != 60) x.add(static_cast<int>(rng.below(5)) * 121 + cell);
    x.end_column();
  }
  return x;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU nanoseconds per sample of f(), run for about `seconds` of CPU time.
template <class F>
double ns_per_sample(F f, int batch, double seconds) {
  f();  // warm
  long calls = 0;
  const double start = cpu_seconds();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 10; ++i) f();
    calls += 10;
    elapsed = cpu_seconds() - start;
  }
  return elapsed * 1e9 / (static_cast<double>(calls) * batch);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 1.0;
  CLI::App app{"nn_bench: the sparse first layer's forward and backward, per sample"};
  app.add_option("--seconds", seconds, "each case's CPU time")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  Rng rng(1);
  std::map<std::string, double> json;
  for (int outputs : {256, 512}) {
    Dense layer(605, outputs, Init::kHeNormal, rng);
    for (int batch : {16, 128, 256}) {
      const SparseBatch x = window_batch(batch, rng);
      Matrix g = Matrix::Ones(outputs, batch);
      const double infer =
          ns_per_sample([&] { layer.forward(x, Mode::kInference); }, batch, seconds);
      const double train = ns_per_sample([&] { layer.forward(x, Mode::kTrain); }, batch, seconds);
      layer.forward(x, Mode::kTrain);
      const double back = ns_per_sample([&] { layer.backward(g, false); }, batch, seconds);
      std::printf(
          "dense 605->%d, batch %3d: forward %7.0f ns/sample (training %7.0f), backward %7.0f "
          "ns/sample\n",
          outputs, batch, infer, train, back);
      std::fflush(stdout);
      const std::string key = "out" + std::to_string(outputs) + "_batch" + std::to_string(batch);
      json[key + "_forward_ns"] = infer;
      json[key + "_train_forward_ns"] = train;
      json[key + "_backward_ns"] = back;
    }
  }
  svc::bench::print_json_line(json);
  return 0;
}
