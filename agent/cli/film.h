// Filming an episode for people to watch (`svc-agent eval --record`).
#pragma once

#include <iosfwd>

#include "run.h"

namespace svc::agent {

// Films the episode of `seed` to `record`: the Figure 3 view before every step and after the
// last, each with its caption. Autoreset is disabled so the last frame shows the ended
// episode.
void record_episode(const RunOptions& o, std::ostream& out);

}  // namespace svc::agent
