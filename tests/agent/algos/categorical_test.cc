// How a learner picks its action from its policy: samples follow the distribution, a
// temperature flattens or sharpens it as softmax(logits / T) would, a masked action is never
// taken, and the policy as trained (T = 1) draws exactly the actions it always drew.
#include "svc/agent/categorical.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>

using namespace svc::agent;
using svc::nn::Matrix;
using svc::nn::Rng;

namespace {

// Column 1 is the policy under test; column 0 is there so the column index matters.
Matrix policy() {
  Matrix p(5, 2);
  p.col(0) << 0.2F, 0.2F, 0.2F, 0.2F, 0.2F;
  p.col(1) << 0.6F, 0.3F, 0.1F, 0.0F, 0.0F;  // actions 3 and 4 masked
  return p;
}

std::array<double, 5> frequencies(double temperature, int draws) {
  const Matrix p = policy();
  Rng rng(7);
  std::array<double, 5> f{};
  for (int k = 0; k < draws; ++k) f[sample_categorical_at(p, 1, temperature, rng)] += 1.0 / draws;
  return f;
}

}  // namespace

TEST_CASE("At temperature 1 a policy draws the very actions sample_categorical draws") {
  const Matrix p = policy();
  Rng a(11), b(11);
  for (int k = 0; k < 10000; ++k)
    REQUIRE(sample_categorical_at(p, 1, 1.0, a) == sample_categorical(p, 1, b));
  REQUIRE(a.next_u64() == b.next_u64());  // one number drawn per action, both ways
}

TEST_CASE("A temperature reshapes the policy as p^(1/T) renormalised, masked actions stay out") {
  const int draws = 200000;
  for (const double t : {0.5, 1.0, 2.0, 4.0}) {
    CAPTURE(t);
    const std::array<double, 3> p{0.6, 0.3, 0.1};
    double total = 0;
    for (const double x : p) total += std::pow(x, 1.0 / t);
    const auto f = frequencies(t, draws);
    for (int i = 0; i < 3; ++i) {
      CAPTURE(i);
      // 200,000 draws: the standard error of a share is at most 0.0011.
      CHECK(f[i] == Approx(std::pow(p[i], 1.0 / t) / total).margin(0.005));
    }
    CHECK(f[3] == 0.0);
    CHECK(f[4] == 0.0);
  }
  // Flatter above 1, sharper below: the most likely action's share moves accordingly.
  CHECK(frequencies(2.0, draws)[0] < 0.55);
  CHECK(frequencies(0.5, draws)[0] > 0.75);
}

TEST_CASE("The most likely action is the argmax, whatever the temperature") {
  const Matrix p = policy();
  Rng rng(3);
  for (const double t : {0.5, 1.0, 3.0}) CHECK(choose_action(p, 1, rng, {true, t}) == 0);
  Rng a(5), b(5);
  CHECK(choose_action(p, 1, a, {false, 2.0}) == sample_categorical_at(p, 1, 2.0, b));
}
