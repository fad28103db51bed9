// A real svc-server on a free loopback port for the duration of a test, and the options to
// reach it.
#pragma once

#include <memory>

#include "run.h"
#include "server_process.h"

namespace svc::agent::test {

struct LocalServer {
  svc::testing::ServerProcess process{SVC_SERVER_BINARY, {"--log-level", "warn"}};

  // A small world: 12 x 12 paper maps, 200-step episodes, walls as bumps.
  RunOptions options(const std::string& algo) const {
    RunOptions o;
    o.algo = algo;
    o.connect = {process.endpoint()};
    o.config.set_height(12);
    o.config.set_width(12);
    o.config.set_max_steps(200);
    o.config.set_collision(v1::COLLISION_BUMP);
    o.report_every_s = 1e9;  // only the final line
    return o;
  }
};

}  // namespace svc::agent::test
