#include "svc/nn/optimizer.h"

#include <stdexcept>
#include <string>

namespace svc::nn {

void Optimizer::restore(std::uint64_t steps, std::vector<Matrix> averages) {
  const auto per = static_cast<std::size_t>(averages_per_parameter());
  if (averages.size() % per != 0)
    throw std::invalid_argument(std::string(kind()) + " state: " + std::to_string(averages.size()) +
                                " averages, not a multiple of " + std::to_string(per));
  set_averages(std::move(averages));
  steps_ = steps;
}

void Optimizer::begin_step(const std::vector<Parameter>& params) {
  make_averages(params);
  ++steps_;
}

}  // namespace svc::nn
