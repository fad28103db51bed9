#include "svc/nn/checkpoint.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/adam.h"
#include "svc/nn/dropout.h"
#include "svc/nn/mlp.h"
#include "svc/nn/rmsprop.h"

using namespace svc::nn;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("svc_nn_ckpt_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

void write_all(const std::string& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void require_error(const std::string& path, const std::string& fragment) {
  try {
    CheckpointReader r(path);
    Rng rng(1);
    Sequential net = make_mlp(10, {8}, 3, rng);
    r.load("policy", net);
    FAIL("no error for " << fragment);
  } catch (const CheckpointError& e) {
    INFO(e.what());
    REQUIRE(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

// What most cases start from: a temporary folder and a small network.
struct Fixture {
  TempDir dir;
  Rng rng{3};
  Sequential net = make_mlp(10, {8}, 3, rng);
};

}  // namespace

TEST_CASE_METHOD(Fixture, "Checkpoint round trip keeps weights and metadata") {
  CheckpointWriter w;
  w.set("algorithm", "a2c");
  w.set("config", "gamma=0.99");
  w.add("policy", net);
  w.save(dir.file("a.ckpt"));

  Rng other(4);
  Sequential loaded = make_mlp(10, {8}, 3, other);
  CheckpointReader r(dir.file("a.ckpt"));
  REQUIRE(r.get("algorithm") == "a2c");
  REQUIRE(r.get("config") == "gamma=0.99");
  REQUIRE_THROWS_AS(r.get("missing"), CheckpointError);
  r.load("policy", loaded);
  auto a = net.parameters(), b = loaded.parameters();
  for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(*a[i].value == *b[i].value);
}

TEST_CASE_METHOD(Fixture, "Every bad checkpoint file is a clear CheckpointError") {
  CheckpointWriter w;
  w.set("algorithm", "a2c");
  w.add("policy", net);
  w.save(dir.file("good.ckpt"));
  const std::string good = read_all(dir.file("good.ckpt"));

  SECTION("missing") {
    require_error(dir.file("nope.ckpt"), "not found");
  }
  SECTION("empty") {
    write_all(dir.file("e.ckpt"), "");
    require_error(dir.file("e.ckpt"), "truncated");
  }
  SECTION("truncated payload") {
    for (std::size_t keep : {std::size_t{10}, std::size_t{20}, good.size() / 2, good.size() - 1}) {
      write_all(dir.file("t.ckpt"), good.substr(0, keep));
      require_error(dir.file("t.ckpt"), "truncated");
    }
  }
  SECTION("trailing garbage") {
    write_all(dir.file("g.ckpt"), good + "xx");
    require_error(dir.file("g.ckpt"), "trailing");
  }
  SECTION("bad magic") {
    std::string b = good;
    b[0] = 'X';
    write_all(dir.file("m.ckpt"), b);
    require_error(dir.file("m.ckpt"), "magic");
  }
  SECTION("other version") {
    std::string b = good;
    b[8] = 9;
    write_all(dir.file("v.ckpt"), b);
    require_error(dir.file("v.ckpt"), "version");
  }
  SECTION("the old format (version 1) is refused by name") {
    std::string b = good;
    b[8] = 1;
    write_all(dir.file("v1.ckpt"), b);
    require_error(dir.file("v1.ckpt"), "version 1 has no optimiser state");
  }
  SECTION("flipped bit in the weights") {
    std::string b = good;
    b[b.size() - 7] ^= 0x10;
    write_all(dir.file("c.ckpt"), b);
    require_error(dir.file("c.ckpt"), "checksum");
  }
  SECTION("another architecture") {
    Sequential wide = make_mlp(10, {16}, 3, rng);
    CheckpointWriter w2;
    w2.add("policy", wide);
    w2.save(dir.file("w.ckpt"));
    require_error(dir.file("w.ckpt"), "architecture mismatch");
  }
  SECTION("no such network") {
    CheckpointWriter w2;
    w2.add("value", net);
    w2.save(dir.file("n.ckpt"));
    require_error(dir.file("n.ckpt"), "no network 'policy'");
  }
  SECTION("a failed load leaves the network untouched") {
    Sequential wide = make_mlp(10, {16}, 3, rng);
    CheckpointWriter w2;
    w2.add("policy", wide);
    w2.save(dir.file("w.ckpt"));
    Sequential target = make_mlp(10, {8}, 3, rng);
    const Matrix before = *target.parameters()[0].value;
    REQUIRE_THROWS_AS(CheckpointReader(dir.file("w.ckpt")).load("policy", target), CheckpointError);
    REQUIRE(*target.parameters()[0].value == before);
  }
}

namespace {

// The quadratic of optimizer_test.cc in a few parameters of different shapes.
struct Problem {
  Matrix a = Matrix::Zero(2, 3), ga = Matrix::Zero(2, 3), b = Matrix::Zero(4, 1),
         gb = Matrix::Zero(4, 1);
  std::vector<Parameter> params() { return {{"a", &a, &ga}, {"b", &b, &gb}}; }
  void compute_grad() {
    ga = (a.array() - 1.5).matrix() * 3.0;
    gb = (b.array() + 0.25).matrix().cwiseProduct(Matrix::Constant(4, 1, 0.7));
  }
};

// k steps, save, then the same `more` steps with the original and with a fresh optimiser
// that loaded the state: the parameters must come out bit for bit the same.
template <typename Opt>
void check_state_round_trip(const std::string& path, Opt make) {
  Problem original;
  auto opt = make();
  for (int i = 0; i < 7; ++i) {
    original.compute_grad();
    opt.step(original.params());
  }
  CheckpointWriter w;
  w.add("opt", opt);
  w.save(path);

  Problem resumed = original, reset = original;
  auto loaded = make(), fresh = make();
  Restore(CheckpointReader(path)).optimizer("opt", loaded, resumed.params()).apply();
  REQUIRE(loaded.steps() == 7);
  for (int i = 0; i < 5; ++i) {
    original.compute_grad();
    opt.step(original.params());
    resumed.compute_grad();
    loaded.step(resumed.params());
    reset.compute_grad();
    fresh.step(reset.params());
  }
  REQUIRE(resumed.a == original.a);
  REQUIRE(resumed.b == original.b);
  // Without the state the same steps land elsewhere: the round trip is what made them equal.
  REQUIRE(reset.a != original.a);
}

}  // namespace

TEST_CASE("An optimiser's state survives a checkpoint: the next steps are bit-identical") {
  TempDir dir;
  SECTION("Adam") {
    check_state_round_trip(dir.file("adam.ckpt"), [] { return Adam({.learning_rate = 0.05}); });
  }
  SECTION("RMSprop") {
    check_state_round_trip(dir.file("rms.ckpt"), [] { return RmsProp({.learning_rate = 0.01}); });
  }
  SECTION("an optimiser that never stepped restores as new") {
    Adam never;
    CheckpointWriter w;
    w.add("opt", never);
    w.save(dir.file("new.ckpt"));
    Problem p;
    Adam loaded;
    Restore(CheckpointReader(dir.file("new.ckpt"))).optimizer("opt", loaded, p.params()).apply();
    REQUIRE(loaded.steps() == 0);
    REQUIRE(loaded.averages().empty());
  }
}

TEST_CASE("Random generators and dropout masks continue where they were saved") {
  TempDir dir;
  Rng rng(11);
  for (int i = 0; i < 5; ++i) rng.normal();  // leaves a spare normal pending
  Sequential net(6);
  net.add<Dropout>(0.5, 99);
  Matrix x = Matrix::Ones(6, 4);
  net.forward(x, Mode::kTrain);
  CheckpointWriter w;
  w.add("rng", rng);
  w.add("net", net);
  w.save(dir.file("r.ckpt"));

  Rng other(12);
  Sequential copy(6);
  copy.add<Dropout>(0.5, 5);
  Restore(CheckpointReader(dir.file("r.ckpt"))).rng("rng", other).network("net", copy).apply();
  for (int i = 0; i < 5; ++i) REQUIRE(other.normal() == rng.normal());
  REQUIRE(other.next_u64() == rng.next_u64());
  REQUIRE(copy.forward(x, Mode::kTrain) == net.forward(x, Mode::kTrain));
}

TEST_CASE_METHOD(Fixture,
                 "A restore is all or nothing: one part that does not fit changes no part") {
  Adam adam;
  Problem p;
  p.compute_grad();
  adam.step(p.params());
  CheckpointWriter w;
  w.add("policy", net);
  w.add("opt", adam);
  w.add("rng", rng);
  w.set_counter("updates", 17);
  w.save(dir.file("all.ckpt"));
  const CheckpointReader r(dir.file("all.ckpt"));

  Rng other(4);
  Sequential target = make_mlp(10, {8}, 3, other);
  const Matrix before = *target.parameters()[0].value;
  const auto rng_before = other.state();
  std::uint64_t updates = 0;
  Adam fresh;
  SECTION("an optimiser of another kind") {
    RmsProp rms;
    REQUIRE_THROWS_WITH(
        Restore(r).network("policy", target).rng("rng", other).optimizer("opt", rms, p.params()),
        Catch::Contains("adam in the file, rmsprop here"));
  }
  SECTION("an optimiser for other parameters") {
    Matrix c = Matrix::Zero(5, 5), gc = c;
    const std::vector<Parameter> others = {{"c", &c, &gc}};
    REQUIRE_THROWS_WITH(Restore(r).network("policy", target).optimizer("opt", fresh, others),
                        Catch::Contains("averages, expected 2"));
  }
  SECTION("a missing counter") {
    REQUIRE_THROWS_WITH(Restore(r).network("policy", target).counter("steps", updates),
                        Catch::Contains("no counter 'steps'"));
  }
  REQUIRE(*target.parameters()[0].value == before);
  REQUIRE(other.state().words == rng_before.words);
  REQUIRE(fresh.steps() == 0);
  REQUIRE(updates == 0);
}

TEST_CASE_METHOD(Fixture, "A state with NaN is not saved, and the good file stays") {
  CheckpointWriter good;
  good.add("policy", net);
  good.save(dir.file("k.ckpt"));
  const std::string before = read_all(dir.file("k.ckpt"));
  (*net.parameters()[1].value)(0, 0) = std::numeric_limits<Scalar>::quiet_NaN();
  CheckpointWriter bad;
  REQUIRE_THROWS_WITH(bad.add("policy", net), Catch::Contains("NaN"));
  REQUIRE(read_all(dir.file("k.ckpt")) == before);
}

TEST_CASE_METHOD(Fixture, "Saving replaces the file atomically and leaves no temporary file") {
  CheckpointWriter w;
  w.add("policy", net);
  w.save(dir.file("a.ckpt"));
  REQUIRE_FALSE(fs::exists(dir.file("a.ckpt.tmp")));
  // A folder that cannot be written: the save fails clearly and the old file is untouched.
  REQUIRE_THROWS_WITH(w.save(dir.file("no_such_folder/a.ckpt")),
                      Catch::Contains("cannot open for writing"));
  REQUIRE_NOTHROW(CheckpointReader(dir.file("a.ckpt")));
}

TEST_CASE_METHOD(Fixture, "The file is the documented protobuf message behind a 24-byte header") {
  CheckpointWriter w;
  w.set("algorithm", "a2c");
  w.add("policy", net);
  w.save(dir.file("p.ckpt"));
  const std::string bytes = read_all(dir.file("p.ckpt"));
  svc::checkpoint::v1::Checkpoint message;
  REQUIRE(message.ParseFromString(bytes.substr(24)));
  REQUIRE(message.metadata().at("algorithm") == "a2c");
  REQUIRE(message.scalar_bytes() == sizeof(Scalar));
  REQUIRE(message.networks().at("policy").parameters_size() == 4);
}
