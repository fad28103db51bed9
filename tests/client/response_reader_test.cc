// The client's reading of replies: a reset's or step's observations stay in the received
// bytes, and everything else is read exactly as protobuf reads it, whatever the field order
// or repetition on the wire.
#include "response_reader.h"

#include <google/protobuf/util/message_differencer.h>

#include <catch2/catch.hpp>
#include <string>

namespace {

namespace v1 = svc::v1;
using google::protobuf::util::MessageDifferencer;

v1::Response step_response(int copies) {
  v1::Response r;
  r.set_request_id(42);
  v1::Batch* b = r.mutable_step()->mutable_batch();
  b->set_num_copies(copies);
  std::string obs;
  for (int i = 0; i < copies * 3; ++i) obs += static_cast<char>(i * 7);
  b->set_observations(obs);
  for (int i = 0; i < copies; ++i) {
    b->add_rewards(0.5f * i);
    b->add_terminated(i % 2);
    b->add_truncated(false);
    b->mutable_infos()->add_steps(i + 1);
    b->mutable_infos()->add_coverage(0.25);
  }
  b->add_final_copies(0);
  b->set_final_observations(obs.substr(0, 3));
  b->mutable_final_infos()->add_steps(9);
  return r;
}

// What read_response() makes of `wire`, observations put back in their batch.
v1::Response read(const std::string& wire, std::string& observations) {
  v1::Response r;
  std::string_view obs;
  REQUIRE(svc::detail::read_response(wire, r, obs));
  observations.assign(obs);
  v1::Batch* batch = r.has_step()    ? r.mutable_step()->mutable_batch()
                     : r.has_reset() ? r.mutable_reset()->mutable_batch()
                                     : nullptr;
  if (batch) {
    // Observations are left out of the batch unless protobuf's own parser did the reading.
    if (batch->observations().empty()) batch->set_observations(observations);
    CHECK(batch->observations() == observations);
  }
  return r;
}

void check_read_as_protobuf_reads(const std::string& wire) {
  v1::Response expected;
  REQUIRE(expected.ParseFromString(wire));
  std::string observations;
  const v1::Response got = read(wire, observations);
  CHECK(MessageDifferencer::Equals(got, expected));
}

}  // namespace

TEST_CASE("a step or reset reply leaves its observations in the received bytes") {
  const v1::Response step = step_response(5);
  const std::string wire = step.SerializeAsString();
  v1::Response r;
  std::string_view obs;
  REQUIRE(svc::detail::read_response(wire, r, obs));
  CHECK(obs == step.step().batch().observations());
  CHECK(obs.data() >= wire.data());
  CHECK(obs.data() + obs.size() <= wire.data() + wire.size());
  CHECK(r.step().batch().observations().empty());
  CHECK(r.step().batch().final_observations() == step.step().batch().final_observations());
  check_read_as_protobuf_reads(wire);

  v1::Response reset;
  reset.set_request_id(3);
  *reset.mutable_reset()->mutable_batch() = step.step().batch();
  check_read_as_protobuf_reads(reset.SerializeAsString());
}

TEST_CASE("fields in another order, repeated or unexpected are read as protobuf reads them") {
  const v1::Response step = step_response(4);
  const std::string wire = step.SerializeAsString();
  // The observations field sent twice: the last one wins.
  v1::Response other = step;
  other.mutable_step()->mutable_batch()->set_observations("abcdefghijkl");
  const std::string twice = wire + other.SerializeAsString();
  check_read_as_protobuf_reads(twice);
  // An error after the step replaces it (one member of the oneof).
  v1::Response error;
  error.mutable_error()->set_code(v1::Error::INTERNAL);
  check_read_as_protobuf_reads(wire + error.SerializeAsString());
  // The request id after the payload, and the batch's fields before its observations.
  v1::Response id;
  id.set_request_id(7);
  check_read_as_protobuf_reads(wire + id.SerializeAsString());
  // Replies without a batch.
  v1::Response hello;
  hello.set_request_id(1);
  hello.mutable_hello()->set_server_version("x");
  check_read_as_protobuf_reads(hello.SerializeAsString());
  check_read_as_protobuf_reads(error.SerializeAsString());
}

TEST_CASE("malformed replies are not read") {
  const std::string wire = step_response(4).SerializeAsString();
  v1::Response r;
  std::string_view obs;
  for (std::size_t cut : {std::size_t(1), wire.size() / 2, wire.size() - 1}) {
    CHECK_FALSE(svc::detail::read_response(wire.substr(0, cut), r, obs));
  }
  CHECK_FALSE(svc::detail::read_response("\xff\xff\xff garbage", r, obs));
}
