// The GIF format: written by our encoder, decoded by Pillow, compared pixel for pixel.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>
#include <utility>

#include "record_test_util.h"
#include "svc/record/episode_recorder.h"

namespace svc::record::test {
namespace {

void record(const std::string& path, const std::vector<Frame>& frames,
            RecorderOptions options = {}) {
  EpisodeRecorder recorder(path, options);
  for (const Frame& f : frames) recorder.add_frame(f.height, f.width, f.rgb);
  recorder.finish();
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("GIF: coloured squares moving decode back exactly and loop at 1/10 s a frame") {
  TempDir dir;
  GifCheck check(dir);
  std::vector<Frame> frames;
  for (int k = 0; k < 12; ++k) {
    Frame f(48, 64, kWhite);
    f.fill_rect(0, 0, 48, 8, kBlack);              // a wall column
    f.fill_rect(8, 16, 8, 8, kGreen);              // dirt that stays
    f.fill_rect(40, 40, 8, 24, kYellow);           // heavy dirt
    f.fill_rect(8, 8 + 4 * (k % 12), 8, 8, kRed);  // the robot, moving right
    f.fill_rect((3 * k) % 40, 56, 8, 8, kBlue);    // something moving down
    frames.push_back(f);
    if (k == 5) frames.push_back(f);  // an unchanged frame: stored as one unchanged pixel
  }
  const std::string path = dir.file("squares.gif");
  {
    EpisodeRecorder recorder(path);
    CHECK(recorder.format() == RecordFormat::kGif);
    for (const Frame& f : frames) recorder.add_frame(f.height, f.width, f.rgb);
    recorder.finish();
    CHECK(recorder.frames() == 13);
    CHECK_FALSE(recorder.truncated());
    CHECK(recorder.output_width() == 64);
    CHECK(recorder.output_height() == 48);
  }
  const std::vector<std::uint8_t> bytes = read_bytes(path);
  REQUIRE(bytes.size() > 13);
  CHECK(std::string(bytes.begin(), bytes.begin() + 6) == "GIF89a");
  CHECK(bytes.back() == 0x3B);  // the trailer
  check.expect(path, frames, std::vector<int>(frames.size(), 10));
  CHECK(check.run());
}

TEST_CASE("GIF: 400x300 noise (codes up to 12 bits and many table resets) decodes exactly") {
  TempDir dir;
  GifCheck check(dir);
  std::vector<Frame> frames;
  Frame f(300, 400);
  f.noise_rect(0, 0, 300, 400, 1);
  frames.push_back(f);
  f.noise_rect(100, 37, 121, 203, 2);  // a changed sub-rectangle at odd offsets
  frames.push_back(f);
  f.set(299, 399, kRed);  // one pixel in the far corner
  f.set(0, 0, kYellow);   // and one in the near one: a full-size rectangle of few changes
  frames.push_back(f);
  f.noise_rect(0, 0, 300, 400, 3);
  frames.push_back(f);
  const std::string path = dir.file("noise.gif");
  record(path, frames);
  check.expect(path, frames);
  CHECK(check.run());
}

TEST_CASE("GIF: frames of tiny and odd sizes, and a long film, decode back exactly") {
  TempDir dir;
  GifCheck check(dir);
  // What a map of a few cells renders to at cell_px 1, and rows or columns of one pixel.
  const std::vector<std::pair<int, int>> sizes{{1, 1},   {1, 2}, {2, 1}, {1, 257},
                                               {257, 1}, {3, 5}, {7, 3}, {13, 17}};
  for (const auto& [height, width] : sizes) {
    std::vector<Frame> frames;
    for (unsigned k = 0; k < 3; ++k) {
      Frame f(height, width);
      f.noise_rect(0, 0, height, width, 20 + k + unsigned(31 * height + width));
      frames.push_back(f);
    }
    const std::string path =
        dir.file("size_" + std::to_string(height) + "x" + std::to_string(width) + ".gif");
    record(path, frames);
    check.expect(path, frames);
  }
  // An episode's film: a robot sweeping a 24 x 32 room row by row for 400 frames, cleaning the
  // dirt it enters, so every frame after the first differs from the one before in two cells.
  std::vector<Frame> film;
  Frame room(24 * 4, 32 * 4, kWhite);
  room.noise_rect(4, 4, 22 * 4, 30 * 4, 9);
  room.fill_rect(0, 0, 4, 32 * 4, kBlack);
  room.fill_rect(23 * 4, 0, 4, 32 * 4, kBlack);
  for (int step = 0; step < 400; ++step) {
    const int row = 1 + (step / 30) % 22, col = 1 + step % 30;
    Frame f = room;
    f.fill_rect(4 * row, 4 * col, 4, 4, kRed);
    film.push_back(f);
    room.fill_rect(4 * row, 4 * col, 4, 4, kYellow);  // visited once the robot has left
  }
  const std::string path = dir.file("film.gif");
  record(path, film);
  check.expect(path, film, std::vector<int>(film.size(), 10));
  CHECK(check.run());
}

TEST_CASE("GIF: colours off the palette become the nearest palette colour") {
  TempDir dir;
  GifCheck check(dir);
  const std::vector<std::pair<Rgb, Rgb>> cases{
      {{250, 10, 10}, kRed},    {{10, 10, 10}, kBlack},    {{100, 100, 100}, kGrey},
      {{170, 170, 170}, kGrey}, {{0, 0, 200}, kBlue},      {{240, 240, 30}, kYellow},
      {{20, 230, 20}, kGreen},  {{200, 200, 190}, kWhite}, {{245, 250, 255}, kWhite},
      {{128, 128, 128}, kGrey},
  };
  Frame input(4, int(cases.size())), expected(4, int(cases.size()));
  for (int x = 0; x < int(cases.size()); ++x)
    for (int y = 0; y < 4; ++y) {
      input.set(y, x, cases[x].first);
      expected.set(y, x, cases[x].second);
    }
  const std::string path = dir.file("nearest.gif");
  record(path, {input});
  check.expect(path, {expected});
  CHECK(check.run());
}

TEST_CASE("GIF: frames wider than max_width shrink by an integer factor by nearest neighbour") {
  TempDir dir;
  GifCheck check(dir);
  // 1700 wide, max 800: factor 3, 566 x 30, each output pixel the middle of its 3x3 block.
  std::vector<Frame> inputs, expected;
  for (unsigned k = 0; k < 3; ++k) {
    Frame in(90, 1700);
    in.noise_rect(0, 0, 90, 1700, 10 + k);
    Frame out(30, 566);
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 566; ++x) out.set(y, x, in.at(3 * y + 1, 3 * x + 1));
    inputs.push_back(in);
    expected.push_back(out);
  }
  const std::string path = dir.file("shrunk.gif");
  EpisodeRecorder recorder(path, {.fps = 10, .max_frames = 2000, .max_width = 800});
  for (const Frame& f : inputs) recorder.add_frame(f.height, f.width, f.rgb);
  recorder.finish();
  CHECK(recorder.output_width() == 566);
  CHECK(recorder.output_height() == 30);
  check.expect(path, expected);

  // Exactly max_width: kept as it is.
  Frame wide(10, 800, kBlue);
  wide.fill_rect(2, 797, 3, 3, kRed);
  const std::string same = dir.file("same.gif");
  record(same, {wide});
  check.expect(same, {wide});
  CHECK(check.run());
}

TEST_CASE("GIF: delays follow fps keeping the total exact and at most 50 fps") {
  TempDir dir;
  GifCheck check(dir);
  std::vector<Frame> frames;
  for (int k = 0; k < 7; ++k) {
    Frame f(8, 8);
    f.set(k, k, kRed);
    frames.push_back(f);
  }
  const std::vector<std::pair<int, std::vector<int>>> cases{
      {30, {3, 4, 3, 3, 4, 3, 3}},  // 100 / 30 s each, rounded so 3 frames take 10/100 s
      {1, {100, 100, 100, 100, 100, 100, 100}},
      {100, {2, 2, 2, 2, 2, 2, 2}},  // viewers stretch 1/100 s to 1/10 s: 2 is the floor
      {4, {25, 25, 25, 25, 25, 25, 25}},
  };
  for (const auto& [fps, delays] : cases) {
    const std::string path = dir.file("fps_" + std::to_string(fps) + ".gif");
    record(path, frames, {.fps = fps, .max_frames = 2000, .max_width = 800});
    check.expect(path, frames, delays);
  }
  CHECK(check.run());
}

TEST_CASE("GIF: frames after max_frames are dropped and truncated() says so") {
  TempDir dir;
  GifCheck check(dir);
  std::vector<Frame> frames;
  for (int k = 0; k < 5; ++k) {
    Frame f(6, 6);
    f.set(k, 0, kGreen);
    frames.push_back(f);
  }
  const std::string path = dir.file("truncated.gif");
  EpisodeRecorder recorder(path, {.fps = 10, .max_frames = 3, .max_width = 800});
  for (int k = 0; k < 3; ++k) recorder.add_frame(6, 6, frames[k].rgb);
  CHECK_FALSE(recorder.truncated());
  for (int k = 3; k < 5; ++k) recorder.add_frame(6, 6, frames[k].rgb);
  recorder.finish();
  CHECK(recorder.truncated());
  CHECK(recorder.frames() == 3);
  CHECK(recorder.dropped_frames() == 2);
  check.expect(path, {frames[0], frames[1], frames[2]});
  CHECK(check.run());
}

TEST_CASE("GIF: the destructor finishes a recording that was not finished") {
  TempDir dir;
  GifCheck check(dir);
  Frame a(5, 7, kYellow), b(5, 7, kYellow);
  b.set(4, 6, kBlue);
  const std::string path = dir.file("unfinished.gif");
  {
    EpisodeRecorder recorder(path);
    recorder.add_frame(5, 7, a.rgb);
    recorder.add_frame(5, 7, b.rgb);
  }
  check.expect(path, {a, b});
  CHECK(check.run());
}

TEST_CASE("GIF: the extension is matched in any case") {
  CHECK(record_format_for("a/b/episode.GIF") == RecordFormat::kGif);
  CHECK(record_format_for("episode.Avi") == RecordFormat::kAvi);
  CHECK(record_format_for("episode.mp4") == RecordFormat::kVideo);
  CHECK(record_format_for("episode") == RecordFormat::kVideo);
}

}  // namespace svc::record::test
