// CurveZMQ: only clients whose key the server lists get in, refusals are logged, key files
// are checked, and without being told otherwise the server listens on loopback only.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "eventually.h"
#include "svc/client/client.h"
#include "svc/curve/keys.h"

using namespace std::chrono_literals;
using svc::testing::eventually;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "svc-curve-XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()));
    path = pattern;
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

int run(const std::string& command) {
  return std::system(command.c_str());
}

svc::ClientOptions curve_options(const std::string& server_pub, const svc::CurveKeyPair& mine) {
  svc::ClientOptions o;
  o.deadline = 1500ms;
  o.curve_server_key = server_pub;
  o.curve_public_key = mine.public_key;
  o.curve_secret_key = mine.secret_key;
  return o;
}

// A CURVE server does not answer ServerProcess's plaintext readiness ping, so it is started
// here and known to be up once it has written its endpoint.
struct CurveServer {
  pid_t pid = -1;
  std::string endpoint, log_path;
  CurveServer(const TempDir& dir, const std::string& key, const std::string& authorized) {
    const std::string endpoint_file = dir / "endpoint";
    log_path = dir / "server.log";
    pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (!std::freopen(log_path.c_str(), "w", stderr)) _exit(126);
      execl(SVC_SERVER_BINARY, SVC_SERVER_BINARY, "--bind", "tcp://127.0.0.1:*", "--endpoint-file",
            endpoint_file.c_str(), "--curve-secret-key", key.c_str(), "--curve-authorized-keys",
            authorized.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    REQUIRE(eventually(
        [&] {
          std::ifstream in(endpoint_file);
          return static_cast<bool>(std::getline(in, endpoint));
        },
        30s));
  }
  ~CurveServer() {
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  std::string log() const {
    std::ifstream in(log_path);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

}  // namespace

TEST_CASE("keygen writes a key pair that the key readers accept", "[curve]") {
  TempDir dir;
  REQUIRE(run(std::string(SVC_SERVER_BINARY) + " keygen --out " + (dir / "server") +
              " > /dev/null") == 0);
  const svc::CurveKeyPair pair = svc::read_curve_key_pair(dir / "server.key");
  CHECK(svc::is_curve_key(pair.public_key));
  CHECK(svc::is_curve_key(pair.secret_key));
  CHECK(svc::read_curve_public_key(dir / "server.pub") == pair.public_key);
  CHECK((fs::status(dir / "server.key").permissions() & fs::perms::others_read) == fs::perms::none);
}

TEST_CASE("bad key files are clear errors", "[curve]") {
  TempDir dir;
  std::ofstream(dir / "bad.pub") << "not-a-key\n";
  CHECK_THROWS_WITH(svc::read_curve_public_key(dir / "bad.pub"), Catch::Contains("line 1"));
  std::ofstream(dir / "half.key") << "public " << svc::generate_curve_key_pair().public_key << "\n";
  CHECK_THROWS_WITH(svc::read_curve_key_pair(dir / "half.key"), Catch::Contains("both"));
  std::ofstream(dir / "authorized") << "# team\n"
                                    << svc::generate_curve_key_pair().public_key << "\n"
                                    << "short\n";
  CHECK_THROWS_WITH(svc::read_curve_authorized_keys(dir / "authorized"), Catch::Contains("line 3"));
  CHECK_THROWS_WITH(svc::read_curve_public_key(dir / "missing.pub"),
                    Catch::Contains("cannot open"));
}

TEST_CASE("an authorized client works, unknown keys and plaintext are refused and logged",
          "[curve]") {
  TempDir dir;
  const svc::CurveKeyPair server_keys = svc::generate_curve_key_pair();
  const svc::CurveKeyPair alice = svc::generate_curve_key_pair();
  const svc::CurveKeyPair mallory = svc::generate_curve_key_pair();
  svc::write_curve_key_files(dir / "server", server_keys);
  std::ofstream(dir / "authorized") << "# who may connect\n" << alice.public_key << "\n";

  CurveServer server(dir, dir / "server.key", dir / "authorized");

  svc::Client good(server.endpoint, curve_options(server_keys.public_key, alice));
  svc::v1::EnvConfig config;
  config.set_height(12);
  config.set_width(12);
  const auto made = good.make(config, 2, 1);
  good.reset(made.handle);
  const std::vector<std::uint8_t> actions(2, 3);
  CHECK(good.step(made.handle, actions).num_copies == 2);

  svc::Client unknown(server.endpoint, curve_options(server_keys.public_key, mallory));
  CHECK_THROWS_AS(unknown.hello(), svc::TimeoutError);
  CHECK(eventually([&] { return server.log().find(mallory.public_key) != std::string::npos; }, 5s));

  svc::ClientOptions plain;
  plain.deadline = 1500ms;
  svc::Client plaintext(server.endpoint, plain);
  CHECK_THROWS_AS(plaintext.hello(), svc::TimeoutError);
  CHECK(eventually([&] { return server.log().find("refused a connection") != std::string::npos; },
                   5s));

  // The authorized client was never disturbed.
  CHECK(good.step(made.handle, actions).num_copies == 2);
}

TEST_CASE("a server with a bad key file refuses to start, saying why", "[curve]") {
  TempDir dir;
  std::ofstream(dir / "server.key") << "garbage\n";
  std::ofstream(dir / "authorized") << "\n";
  const int status =
      run(std::string(SVC_SERVER_BINARY) + " --bind tcp://127.0.0.1:0" + " --curve-secret-key " +
          (dir / "server.key") + " --curve-authorized-keys " + (dir / "authorized") + " 2> " +
          (dir / "log"));
  CHECK(WEXITSTATUS(status) != 0);
  std::ifstream in(dir / "log");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  CHECK_THAT(log, Catch::Contains("server.key"));
}

TEST_CASE("the default bind is loopback", "[curve][bind]") {
  TempDir dir;
  const std::string endpoint_file = dir / "endpoint";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl(SVC_SERVER_BINARY, SVC_SERVER_BINARY, "--endpoint-file", endpoint_file.c_str(),
          "--log-level", "warn", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string endpoint;
  const bool started = eventually(
      [&] {
        std::ifstream in(endpoint_file);
        return static_cast<bool>(std::getline(in, endpoint));
      },
      10s);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(started);
  CHECK(endpoint == "tcp://127.0.0.1:5555");
}
