// The learning curve of `svc-agent train --log`: one CSV row per progress line. A resumed run
// continues the file: the rows after the checkpoint's step (written before the run was
// killed, and done again now) are dropped first, so steps and episodes never jump back.
#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "svc/agent/trainer.h"

namespace svc::agent {

class TrainingLog {
 public:
  // A new file (truncating any old one), or with `continue_after` the existing file kept up
  // to that step. Throws std::runtime_error when the file cannot be written or is not a log
  // of this program.
  TrainingLog(const std::string& path, std::optional<std::uint64_t> continue_after);
  void write(const Progress& progress);

  static const std::string& header();

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace svc::agent
