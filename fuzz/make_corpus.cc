// Writes the fuzzer's seed corpus: one valid request of every kind and a few near misses,
// each as the harness reads it (a client byte, then a serialized svc.v1.Request).
#include <cstdio>
#include <fstream>
#include <string>

#include "svc/v1/svc.pb.h"

namespace {

int written = 0;

void write(const std::string& dir, const svc::v1::Request& request, char client = 0) {
  std::ofstream out(dir + "/seed_" + std::to_string(written++), std::ios::binary);
  out << client << request.SerializeAsString();
}

svc::v1::Request with_id(std::uint64_t id) {
  svc::v1::Request r;
  r.set_request_id(id);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  using namespace svc::v1;

  Request hello = with_id(1);
  hello.mutable_hello()->set_protocol_version(PROTOCOL_VERSION_CURRENT);
  hello.mutable_hello()->set_client_name("corpus");
  write(dir, hello);
  hello.mutable_hello()->set_protocol_version(7);
  write(dir, hello);

  std::uint64_t id = 10;
  for (Generator g : {GENERATOR_PAPER, GENERATOR_ROOMS, GENERATOR_FILE}) {
    for (ObservationMode mode : {OBSERVATION_MODE_GRAY, OBSERVATION_MODE_RGB,
                                 OBSERVATION_MODE_CELLS, OBSERVATION_MODE_MEMORY}) {
      Request make = with_id(id++);
      MakeRequest* m = make.mutable_make();
      m->set_num_copies(1 + id % 4);
      m->set_seed(id);
      m->set_autoreset(static_cast<AutoresetMode>(1 + id % 3));
      EnvConfig* c = m->mutable_config();
      c->set_generator(g);
      c->set_observation(mode);
      if (mode == OBSERVATION_MODE_MEMORY) c->set_memory_levels(1 + id % 5);
      c->set_height(12);
      c->set_width(16);
      c->set_max_steps(50);
      c->set_collision(id % 2 ? COLLISION_BUMP : COLLISION_TERMINATE);
      if (g == GENERATOR_FILE) {
        c->set_map_data(
            "##########\n#R..dd...#\n#.##..B..#\n#..d.....#\n#.....##.#\n#..B...d.#\n"
            "#........#\n##########\n");
      }
      write(dir, make);
    }
  }
  Request bad_make = with_id(id++);
  bad_make.mutable_make()->mutable_config()->set_height(5000);
  write(dir, bad_make);

  for (std::uint64_t handle = 1; handle <= 3; ++handle) {
    Request reset = with_id(id++);
    reset.mutable_reset()->set_handle(handle);
    write(dir, reset);
    reset.mutable_reset()->set_seed(99);
    reset.mutable_reset()->add_copies(0);
    write(dir, reset);

    Request step = with_id(id++);
    step.mutable_step()->set_handle(handle);
    step.mutable_step()->set_actions(std::string("\x00\x01\x02\x03", handle));
    write(dir, step);
    step.mutable_step()->set_actions(std::string("\x04\x09", 2));
    write(dir, step, 1);

    Request render = with_id(id++);
    render.mutable_render()->set_handle(handle);
    render.mutable_render()->set_format(handle % 2 ? RENDER_FORMAT_PNG : RENDER_FORMAT_RGB);
    write(dir, render);

    Request close = with_id(id++);
    close.mutable_close()->set_handle(handle);
    write(dir, close, static_cast<char>(handle % 3));
  }
  Request ping = with_id(id++);
  ping.mutable_ping()->set_payload("ping");
  write(dir, ping);
  std::printf("make_corpus: %d seeds in %s\n", written, dir.c_str());
  return 0;
}
