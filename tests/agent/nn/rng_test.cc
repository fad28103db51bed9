#include "svc/nn/rng.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "svc/nn/init.h"

using namespace svc::nn;

TEST_CASE("Rng is deterministic per seed and differs between seeds") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    REQUIRE(x == b.next_u64());
    (void)c;
  }
  Rng d(42), e(43);
  REQUIRE(d.next_u64() != e.next_u64());
}

TEST_CASE("Rng samples have the expected moments") {
  Rng rng(7);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    sum += z;
    sq += z * z;
  }
  REQUIRE(std::abs(sum / n) < 0.01);
  REQUIRE(std::abs(sq / n - 1.0) < 0.02);
  int counts[5] = {};
  for (int i = 0; i < 50000; ++i) ++counts[rng.below(5)];
  for (int c : counts) REQUIRE(std::abs(c - 10000) < 400);
}

TEST_CASE("Initialisers respect their scale and are seeded") {
  Rng r1(1), r2(1);
  Matrix w1(64, 128), w2(64, 128);
  initialize(w1, Init::kGlorotUniform, r1);
  initialize(w2, Init::kGlorotUniform, r2);
  REQUIRE(w1 == w2);
  const double limit = std::sqrt(6.0 / (64 + 128));
  REQUIRE(w1.cwiseAbs().maxCoeff() <= limit);
  Matrix he(256, 512);
  initialize(he, Init::kHeNormal, r1);
  const double var = he.squaredNorm() / static_cast<double>(he.size());
  REQUIRE(std::abs(var - 2.0 / 512) < 0.1 * 2.0 / 512);
}
