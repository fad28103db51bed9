// svc-server --metrics: a real server scraped over loopback HTTP. The page is what Prometheus'
// own checker accepts, its counters move by exactly the requests and steps a client made, and
// a bad HTTP request gets a 4xx without hurting the server.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "http_get.h"
#include "raw_dealer.h"
#include "server_process.h"
#include "svc/client/client.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::http_exchange;
using svc::testing::http_get;
using svc::testing::RawDealer;
using svc::testing::ServerProcess;
using namespace std::chrono_literals;

ServerProcess metrics_server() {
  return ServerProcess(SVC_SERVER_BINARY, {"--metrics", "127.0.0.1:0", "--log-level", "warn"});
}

// A scraped page: every sample by its series (name and labels, as written).
std::map<std::string, double> samples(const std::string& page) {
  std::map<std::string, double> out;
  std::istringstream in(page);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.rfind(' ');
    REQUIRE(space != std::string::npos);
    out[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return out;
}

std::map<std::string, double> scrape(const ServerProcess& server) {
  const auto reply = http_get(server.metrics_address());
  REQUIRE(reply.status == 200);
  return samples(reply.body);
}

double at(const std::map<std::string, double>& s, const std::string& series) {
  const auto it = s.find(series);
  return it == s.end() ? 0.0 : it->second;
}

std::string requests(const std::string& kind, const std::string& code) {
  return "svc_requests_total{kind=\"" + kind + "\",code=\"" + code + "\"}";
}

std::string duration(const std::string& part, const std::string& kind, const std::string& le = "") {
  return "svc_request_duration_seconds_" + part + "{kind=\"" + kind + "\"" +
         (le.empty() ? "" : ",le=\"" + le + "\"") + "}";
}

bool promtool_installed() {
  return std::system("command -v promtool > /dev/null 2>&1") == 0;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `promtool <args>` on `input` (a file); its exit code and output.
std::pair<int, std::string> promtool(const std::string& args, const std::string& input) {
  const std::string out = input + ".out";
  const int rc = std::system(("promtool " + args + " < " + input + " > " + out + " 2>&1").c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_all(out)};
}

struct TempDir {
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "svc-metrics-test-XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()));
    path = pattern;
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = path + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  std::string path;
};

v1::EnvConfig small() {
  v1::EnvConfig c;
  c.set_height(12);
  c.set_width(12);
  c.set_collision(v1::COLLISION_BUMP);
  return c;
}

}  // namespace

TEST_CASE("a scrape of --metrics is a page promtool check metrics accepts") {
  ServerProcess server = metrics_server();
  svc::Client client(server.endpoint());
  const auto h = client.make(small(), 4, 1).handle;
  client.reset(h);
  client.step(h, std::vector<std::uint8_t>(4, 1));
  CHECK_THROWS_AS(client.step(h + 1, std::vector<std::uint8_t>(4, 1)), svc::ServerError);

  const auto reply = http_get(server.metrics_address());
  REQUIRE(reply.status == 200);
  CHECK(reply.head.find("Content-Type: text/plain; version=0.0.4") != std::string::npos);
  for (const char* name :
       {"svc_requests_total", "svc_request_duration_seconds", "svc_env_steps_total", "svc_clients",
        "svc_handles", "svc_copies", "svc_worker_queue_depth", "svc_build_info"}) {
    CHECK(reply.body.find(std::string("# TYPE ") + name + " ") != std::string::npos);
  }
  if (!promtool_installed()) {
    std::printf(
        "promtool is not installed (Debian package prometheus, which "
        "scripts/install-deps.sh installs): the page is not checked by it\n");
    WARN("promtool is not installed: skipped");
    return;
  }
  TempDir dir;
  const auto [rc, output] = promtool("check metrics", dir.file("page.txt", reply.body));
  INFO(output);
  CHECK(rc == 0);
  CHECK(output.empty());
}

TEST_CASE("metrics count exactly the requests, refusals and env steps a client made") {
  ServerProcess server = metrics_server();
  const auto before = scrape(server);

  svc::Client client(server.endpoint());  // its first call says hello
  const auto eight = client.make(small(), 8, 1).handle;
  const auto three = client.make(small(), 3, 2).handle;
  client.reset(eight);
  client.reset(three);
  svc::Batch batch;
  for (int i = 0; i < 25; ++i) client.step(eight, std::vector<std::uint8_t>(8, i % 4), batch);
  for (int i = 0; i < 7; ++i) client.step(three, std::vector<std::uint8_t>(3, i % 4), batch);
  CHECK_THROWS_AS(client.step(eight, std::vector<std::uint8_t>(7, 0)), svc::ServerError);
  CHECK_THROWS_AS(client.step(eight + 100, std::vector<std::uint8_t>(8, 0)), svc::ServerError);
  for (int i = 0; i < 3; ++i) client.ping();
  client.close(eight);
  RawDealer raw(server.endpoint());
  raw.send({"not a request"});
  REQUIRE(raw.receive_response().error().code() == v1::Error::INVALID_ARGUMENT);

  const auto after = scrape(server);
  const auto delta = [&](const std::string& series) {
    return at(after, series) - at(before, series);
  };
  CHECK(delta(requests("hello", "OK")) == 1);
  CHECK(delta(requests("make", "OK")) == 2);
  CHECK(delta(requests("reset", "OK")) == 2);
  CHECK(delta(requests("step", "OK")) == 32);
  CHECK(delta(requests("step", "INVALID_ARGUMENT")) == 1);  // 7 actions for 8 copies
  CHECK(delta(requests("step", "NOT_FOUND")) == 1);
  CHECK(delta(requests("ping", "OK")) == 3);
  CHECK(delta(requests("close", "OK")) == 1);
  CHECK(delta(requests("unknown", "INVALID_ARGUMENT")) == 1);
  CHECK(delta("svc_env_steps_total") == 25 * 8 + 7 * 3);
  // Every request is in its kind's histogram, refusals too; the buckets add up to the count.
  CHECK(delta(duration("count", "step")) == 34);
  CHECK(delta(duration("bucket", "step", "+Inf")) == 34);
  CHECK(delta(duration("count", "make")) == 2);
  CHECK(at(after, duration("sum", "step")) > at(before, duration("sum", "step")));
  CHECK(at(after, duration("bucket", "step", "5e-05")) <=
        at(after, duration("bucket", "step", "0.0001")));
  // Refusals of other kinds and codes get their series only once one happens.
  CHECK(after.count(requests("render", "NOT_FOUND")) == 0);

  CHECK(at(after, "svc_handles") == 1);
  CHECK(at(after, "svc_copies") == 3);
  CHECK(at(after, "svc_cells") == 3 * 12 * 12);
  CHECK(at(after, "svc_clients") == 1);
  CHECK(at(after, "svc_worker_queue_depth") == 0);
  CHECK(at(after, "svc_build_info{version=\"" + client.hello().server_version() +
                      "\",protocol_version=\"1\"}") == 1);

  svc::Client other(server.endpoint());
  other.make(small(), 2, 3);
  const auto two_clients = scrape(server);
  CHECK(at(two_clients, "svc_clients") == 2);
  CHECK(at(two_clients, "svc_handles") == 2);
  CHECK(at(two_clients, "svc_copies") == 5);
  client.close(three);
  const auto one_left = scrape(server);
  CHECK(at(one_left, "svc_clients") == 1);
  CHECK(at(one_left, "svc_handles") == 1);
  // The scrapes themselves are not requests.
  CHECK(at(one_left, requests("hello", "OK")) - at(before, requests("hello", "OK")) == 2);
}

TEST_CASE("bad HTTP requests to --metrics get a 4xx and the server serves on") {
  ServerProcess server = metrics_server();
  const std::string& address = server.metrics_address();
  // A scraper that opened a connection and sent half a request holds up nobody.
  std::thread idle([&] { http_exchange(address, "GET /metr", 1500ms); });

  static constexpr char kJunk[] = "GET /metrics HTTP/1.1\r\n\0\xff\r\n\r\n";
  struct Case {
    std::string raw;
    int status;
  };
  const std::vector<Case> cases = {
      {"GET /nothing HTTP/1.1\r\nHost: x\r\n\r\n", 404},
      {"GET / HTTP/1.1\r\n\r\n", 404},
      {"POST /metrics HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello", 405},
      {"DELETE /metrics HTTP/1.0\r\n\r\n", 405},
      {"this is not http\r\n\r\n", 400},
      {"GET /metrics\r\n\r\n", 400},
      {"GET /metrics HTTP/1.1\r\nno colon here\r\n\r\n", 400},
      {"GET metrics HTTP/1.1\r\n\r\n", 400},
      {std::string(kJunk, sizeof kJunk - 1), 400},
      {"GET /metrics HTTP/2.0\r\n\r\n", 505},
      {"GET /metrics HTTP/1.1\r\nX-Long: " + std::string(10000, 'a') + "\r\n\r\n", 431},
      {"GET /metrics?name[]=svc_handles HTTP/1.1\r\n\r\n", 200},
      {"GET /metrics HTTP/1.0\n\n", 200},
  };
  for (const Case& c : cases) {
    INFO(c.raw.substr(0, 60));
    const auto reply = http_exchange(address, c.raw);
    CHECK(reply.status == c.status);
    if (c.status == 405) CHECK(reply.head.find("Allow: GET, HEAD") != std::string::npos);
    if (c.status != 200) CHECK(!reply.body.empty());  // says what went wrong
  }
  const auto head = http_exchange(address, "HEAD /metrics HTTP/1.1\r\n\r\n");
  CHECK(head.status == 200);
  CHECK(head.head.find("Content-Length: ") != std::string::npos);
  CHECK(head.body.empty());
  // Connections that close at once, or send a few bytes and close.
  for (const char* raw : {"", "G", "GET /metrics HTTP/1.1\r\n"}) http_exchange(address, raw, 50ms);

  CHECK(scrape(server).count("svc_handles") == 1);
  CHECK(svc::testing::ping_server(server.endpoint(), 5s));
  CHECK(server.running());
  idle.join();
}

TEST_CASE("the metrics bind loopback unless an address is named, and a bad address is refused") {
  ServerProcess server(SVC_SERVER_BINARY, {"--metrics", "0", "--log-level", "info"});
  CHECK(server.metrics_address().rfind("127.0.0.1:", 0) == 0);
  CHECK(http_get(server.metrics_address()).status == 200);
  CHECK(server.log().find("metrics on http://" + server.metrics_address() + "/metrics") !=
        std::string::npos);

  ServerProcess off(SVC_SERVER_BINARY, {"--log-level", "info"});
  CHECK(off.metrics_address().empty());
  CHECK(off.log().find("metrics") == std::string::npos);

  for (const char* bad : {"localhost", "127.0.0.1:99999", "10.255.255.1:9464"}) {
    INFO(bad);
    try {
      ServerProcess refused(SVC_SERVER_BINARY, {"--metrics", bad}, 0, 10s);
      FAIL("the server started with --metrics " << bad);
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find(std::string("--metrics ") + bad) != std::string::npos);
    }
  }
}

TEST_CASE("docs/operations.md's Prometheus scrape config is one promtool check config accepts") {
  const std::string doc = read_all(SVC_SOURCE_DIR "/docs/operations.md");
  const std::size_t scrape = doc.find("scrape_configs:");
  REQUIRE(scrape != std::string::npos);
  const std::size_t begin = doc.rfind("```yaml\n", scrape);
  const std::size_t end = doc.find("```", scrape);
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  const std::string config = doc.substr(begin + 8, end - begin - 8);
  CHECK(config.find("/metrics") != std::string::npos);
  if (!promtool_installed()) {
    std::printf(
        "promtool is not installed (Debian package prometheus): the config is not checked\n");
    WARN("promtool is not installed: skipped");
    return;
  }
  TempDir dir;
  const std::string file = dir.file("prometheus.yml", config);
  const auto [rc, output] = promtool("check config " + file, "/dev/null");
  INFO(output);
  CHECK(rc == 0);
}
