// One copy's episode metrics as plain typed members, decoded once from a reply, so that a
// training loop reads them without touching protobuf; and by name, so that tools that list
// every metric (eval's summary and CSV) need no change when svc.proto gains one.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "svc/v1/vocabulary.h"

namespace svc {

// The metrics of one copy's episode so far (docs/world.md, Infos and metrics): a member per
// field of svc.proto's Infos, of its type and name (`episode_return` is the metric "return").
// metric_names() and metric() reach them by the metrics' names, for code that lists them all.
struct Info {
#define SVC_CLIENT_INFO_MEMBER(field, spec_name, type) type field = 0;
  SVC_V1_METRICS(SVC_CLIENT_INFO_MEMBER)
#undef SVC_CLIENT_INFO_MEMBER
};

// The metrics' names (docs/world.md, Infos and metrics), in svc.proto's order.
const std::vector<std::string>& metric_names();
// The metric named `name`; std::invalid_argument for an unknown one.
double metric(const Info& info, std::string_view name);

}  // namespace svc
