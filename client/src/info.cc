// The metrics by their names (docs/world.md, Infos and metrics), for code that lists them all
// (eval's summary and CSV).
#include "svc/client/info.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace svc {

const std::vector<std::string>& metric_names() {
#define SVC_CLIENT_METRIC_NAME(field, spec_name, type) spec_name,
  static const std::vector<std::string> names = {SVC_V1_METRICS(SVC_CLIENT_METRIC_NAME)};
#undef SVC_CLIENT_METRIC_NAME
  return names;
}

double metric(const Info& info, std::string_view name) {
#define SVC_CLIENT_METRIC_BY_NAME(field, spec_name, type) \
  if (name == spec_name) return static_cast<double>(info.field);
  SVC_V1_METRICS(SVC_CLIENT_METRIC_BY_NAME)
#undef SVC_CLIENT_METRIC_BY_NAME
  throw std::invalid_argument("unknown metric " + std::string(name));
}

}  // namespace svc
