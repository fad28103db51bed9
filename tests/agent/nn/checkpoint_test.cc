#include "svc/nn/checkpoint.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "svc/nn/mlp.h"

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

}  // namespace

TEST_CASE("Checkpoint round trip keeps weights and metadata") {
  TempDir dir;
  Rng rng(3);
  Sequential net = make_mlp(10, {8}, 3, rng);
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

TEST_CASE("Every bad checkpoint file is a clear CheckpointError") {
  TempDir dir;
  Rng rng(3);
  Sequential net = make_mlp(10, {8}, 3, rng);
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
    for (std::size_t keep : {std::size_t{10}, std::size_t{28}, good.size() / 2, good.size() - 1}) {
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
