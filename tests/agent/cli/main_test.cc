// svc-agent's command line as a user meets it: what it says when the server refuses what the
// user gave it.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "agent_process.h"
#include "server_fixture.h"

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The server reads a map file's bytes as config.map_data and names that field; the user gave
// a file, so svc-agent names the file too, for train and eval alike, and exits 1.
TEST_CASE("svc-agent names the map file the server refused") {
  svc::agent::test::LocalServer server;
  const std::string map =
      (fs::temp_directory_path() / ("svc_main_test_" + std::to_string(::getpid()) + "_bad.txt"))
          .string();
  std::ofstream(map) << "#####\n#R.x#\n#####\n";
  const std::string endpoint = server.process.endpoint();
  for (const std::string command : {"train", "eval"}) {
    DYNAMIC_SECTION(command) {
      std::vector<std::string> args = {command,  "--algo", "random",         "--connect",
                                       endpoint, "--set",  "map_file=" + map};
      if (command == "train")
        args = {command, "--algo",          "a2c",     "--connect", endpoint,
                "--set", "map_file=" + map, "--steps", "100"};
      svc::agent::test::AgentProcess agent(args);
      const auto code = agent.wait(60s);
      INFO(agent.output());
      CHECK(code == 1);  // as any refusal; the message is what names the file
      CHECK_THAT(agent.output(), Catch::Contains("unknown character 'x' at line 2, column 4") &&
                                     Catch::Contains("[config.map_data]") &&
                                     Catch::Contains("map_file '" + map + "'"));
    }
  }
  SECTION("a refusal of another field names no file") {
    std::ofstream(map) << "#####\n#R.d#\n#####\n";
    svc::agent::test::AgentProcess agent({"eval", "--algo", "random", "--connect", endpoint,
                                          "--set", "map_file=" + map, "--set", "observation=memory",
                                          "--set", "memory_levels=100"});
    const auto code = agent.wait(60s);
    INFO(agent.output());
    CHECK(code == 1);
    CHECK_THAT(agent.output(),
               Catch::Contains("[config.memory_levels]") && !Catch::Contains("map_file '"));
  }
  fs::remove(map);
}
