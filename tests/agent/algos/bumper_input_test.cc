// The bumper input as a learner tracks it: a bump is the move chosen last when the window
// did not change, and a new episode starts with none.
#include "svc/agent/bumper_input.h"

#include <catch2/catch.hpp>
#include <vector>

using namespace svc::agent;

TEST_CASE(
    "The bumper shows the last move when the window stayed the same, until the episode ends") {
  FeatureSpec f;
  f.encoding = Encoding::kCellOneHot;
  f.frames = 2;  // one-hot frames: a bump is the newest two frames alike
  f.frames_used = 1;
  f.frame_cells = 1;
  f.side = 1;
  f.bumper = true;
  BumperInput bumper;
  // Two copies; each observation is (older frame, newer frame).
  const std::vector<std::uint8_t> same = {255, 255, 255, 255}, moved = {255, 226, 255, 226};
  auto sense = [&](const std::vector<std::uint8_t>& data) {
    const auto s = bumper.sense(Observations{data, 2, 2}, f);
    return std::vector<int>(s.begin(), s.end());
  };
  REQUIRE(sense(same) == std::vector<int>{-1, -1});  // no move tried yet
  bumper.chose(0, 2);
  bumper.chose(1, 1);
  REQUIRE(sense(same) == std::vector<int>{2, 1});
  REQUIRE(sense(moved) == std::vector<int>{-1, -1});

  const std::vector<std::uint8_t> actions = {2, 1}, ended = {1, 0}, running = {0, 0};
  const std::vector<float> rewards = {0, 0};
  bumper.episodes_ended(Transition{Observations{same, 2, 2}, actions, rewards, ended, running,
                                   Observations{same, 2, 2}});
  REQUIRE(sense(same) == std::vector<int>{-1, 1});

  f.bumper = false;  // without the input, never a bump
  REQUIRE(sense(same) == std::vector<int>{-1, -1});
}
