// What goes wrong: bad paths, bad frames, no frames, a full disk, misuse.
#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>

#include "record_test_util.h"
#include "svc/record/episode_recorder.h"

namespace svc::record::test {
namespace {

// The exception's message, or "" if `f` does not throw E.
template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("errors: a file that cannot be created fails in the constructor and is named") {
  for (const char* name : {"/nonexistent-dir/episode.gif", "/nonexistent-dir/episode.avi",
                           "/nonexistent-dir/episode.mp4"}) {
    INFO(name);
    const std::string message =
        message_of<std::runtime_error>([&] { EpisodeRecorder recorder(name); });
    CHECK(contains(message, name));
  }
}

TEST_CASE("errors: an extension no video writer knows fails in the constructor") {
  TempDir dir;
  const std::string path = dir.file("episode.nosuchformat");
  const std::string message =
      message_of<std::runtime_error>([&] { EpisodeRecorder recorder(path); });
  CHECK(contains(message, path));
  CHECK(contains(message, ".gif"));
  CHECK(contains(message, ".avi"));
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("errors: a frame of another size than the first is refused and the next good one kept") {
  TempDir dir;
  for (const char* name : {"size.gif", "size.avi"}) {
    const std::string path = dir.file(name);
    EpisodeRecorder recorder(path);
    Frame first(10, 20), other(10, 21);
    recorder.add_frame(10, 20, first.rgb);
    const std::string message =
        message_of<std::invalid_argument>([&] { recorder.add_frame(10, 21, other.rgb); });
    CHECK(contains(message, path));
    CHECK(contains(message, "21x10"));
    CHECK(contains(message, "20x10"));
    recorder.add_frame(10, 20, first.rgb);
    recorder.finish();
    CHECK(recorder.frames() == 2);
  }
}

TEST_CASE("errors: rgb of the wrong length or a non-positive size is refused") {
  TempDir dir;
  EpisodeRecorder recorder(dir.file("length.gif"));
  Frame f(4, 4);
  CHECK_THROWS_AS(recorder.add_frame(4, 5, f.rgb), std::invalid_argument);
  CHECK_THROWS_AS(recorder.add_frame(0, 4, {}), std::invalid_argument);
  CHECK_THROWS_AS(recorder.add_frame(-1, -4, f.rgb), std::invalid_argument);
  // None of those fixed the size: a 4x4 frame is still the first.
  recorder.add_frame(4, 4, f.rgb);
  recorder.finish();
  CHECK(recorder.frames() == 1);
}

TEST_CASE("errors: finish() with no frames throws and leaves no file") {
  TempDir dir;
  for (const char* name : {"empty.gif", "empty.avi"}) {
    const std::string path = dir.file(name);
    EpisodeRecorder recorder(path);
    const std::string message = message_of<std::runtime_error>([&] { recorder.finish(); });
    CHECK(contains(message, path));
    CHECK(contains(message, "no frames"));
    CHECK_FALSE(std::filesystem::exists(path));
    CHECK_NOTHROW(recorder.finish());  // already finished: nothing more to say
  }
  // From the destructor: reported on stderr, not thrown.
  const std::string path = dir.file("empty_destructor.gif");
  CHECK_NOTHROW([&] { EpisodeRecorder recorder(path); }());
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("errors: a write error (a full disk) is a runtime_error naming the file") {
  if (!std::filesystem::exists("/dev/full")) return;
  TempDir dir;
  const std::string path = dir.file("full.gif");
  std::filesystem::create_symlink("/dev/full", path);
  Frame f(300, 400);
  const std::string message = message_of<std::runtime_error>([&] {
    EpisodeRecorder recorder(path);
    for (unsigned k = 0; k < 4; ++k) {
      f.noise_rect(0, 0, 300, 400, k);
      recorder.add_frame(f.height, f.width, f.rgb);
    }
    recorder.finish();
  });
  CHECK(contains(message, path));
}

TEST_CASE("errors: add_frame after finish() is a logic error and bad options are refused") {
  TempDir dir;
  EpisodeRecorder recorder(dir.file("done.gif"));
  Frame f(2, 2);
  recorder.add_frame(2, 2, f.rgb);
  recorder.finish();
  CHECK_THROWS_AS(recorder.add_frame(2, 2, f.rgb), std::logic_error);

  CHECK_THROWS_AS(EpisodeRecorder(dir.file("a.gif"), {.fps = 0}), std::invalid_argument);
  CHECK_THROWS_AS(EpisodeRecorder(dir.file("b.gif"), {.fps = 10, .max_frames = 0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(EpisodeRecorder(dir.file("c.gif"), {.fps = 10, .max_frames = 5, .max_width = 0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(EpisodeRecorder(""), std::invalid_argument);
}

}  // namespace svc::record::test
