// The video formats: written through OpenCV's VideoWriter, read back with VideoCapture; and
// the caption band below frames, which reads back the same way.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "record_test_util.h"
#include "svc/record/episode_recorder.h"

namespace svc::record::test {
namespace {

// Test frames: white, a red 40x40 block moving right, a fixed blue and green block.
Frame moving_block(int k, int height = 120, int width = 160) {
  Frame f(height, width, kWhite);
  f.fill_rect(8, 4 * k, 40, 40, kRed);
  f.fill_rect(64, 16, 48, 48, kBlue);
  f.fill_rect(64, 96, 48, 48, kGreen);
  return f;
}

// MJPEG is lossy (and subsamples chroma): a colour is right if within this of each channel,
// measured at the middle of a block, away from the blurred edges.
constexpr int kTolerance = 40;

bool near(const cv::Mat& bgr, int y, int x, Rgb want) {
  const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
  return std::abs(p[2] - want[0]) <= kTolerance && std::abs(p[1] - want[1]) <= kTolerance &&
         std::abs(p[0] - want[2]) <= kTolerance;
}

std::vector<cv::Mat> read_all(const std::string& path) {
  cv::VideoCapture capture(path);
  REQUIRE(capture.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat f; capture.read(f);) frames.push_back(f.clone());
  return frames;
}

// Pixels of the rows [top, bottom) brighter than 200 in every channel.
int bright_pixels(const cv::Mat& bgr, int top, int bottom) {
  int n = 0;
  for (int y = top; y < bottom; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      n += p[0] > 200 && p[1] > 200 && p[2] > 200;
    }
  return n;
}

}  // namespace

TEST_CASE("AVI: MJPG frames read back with the right count and size and colours") {
  TempDir dir;
  const std::string path = dir.file("episode.avi");
  {
    EpisodeRecorder recorder(path, {.fps = 10, .max_frames = 2000, .max_width = 800});
    CHECK(recorder.format() == RecordFormat::kAvi);
    for (int k = 0; k < 25; ++k) {
      const Frame f = moving_block(k);
      recorder.add_frame(f.height, f.width, f.rgb);
    }
    recorder.finish();
    CHECK(recorder.frames() == 25);
  }
  cv::VideoCapture capture(path);
  REQUIRE(capture.isOpened());
  CHECK(capture.get(cv::CAP_PROP_FPS) == Approx(10.0));
  const std::vector<cv::Mat> frames = read_all(path);
  REQUIRE(frames.size() == 25);
  for (int k = 0; k < 25; ++k) {
    INFO("frame " << k);
    REQUIRE(frames[k].cols == 160);
    REQUIRE(frames[k].rows == 120);
    CHECK(near(frames[k], 28, 4 * k + 20, kRed));
    CHECK(near(frames[k], 88, 40, kBlue));
    CHECK(near(frames[k], 88, 120, kGreen));
    CHECK(near(frames[k], 116, 80, kWhite));
  }
}

TEST_CASE("AVI: wide frames shrink like GIF ones and max_frames applies") {
  TempDir dir;
  const std::string path = dir.file("wide.avi");
  EpisodeRecorder recorder(path, {.fps = 5, .max_frames = 4, .max_width = 100});
  for (int k = 0; k < 6; ++k) {
    const Frame f = moving_block(k);  // 160 wide: factor 2, 80 x 60
    recorder.add_frame(f.height, f.width, f.rgb);
  }
  recorder.finish();
  CHECK(recorder.truncated());
  CHECK(recorder.output_width() == 80);
  CHECK(recorder.output_height() == 60);
  const std::vector<cv::Mat> frames = read_all(path);
  REQUIRE(frames.size() == 4);
  CHECK(frames[0].cols == 80);
  CHECK(frames[0].rows == 60);
  CHECK(near(frames[3], 44, 20, kBlue));
}

TEST_CASE("MP4: written if this OpenCV has an MPEG-4 writer or else a clear error") {
  TempDir dir;
  const std::string path = dir.file("episode.mp4");
  try {
    EpisodeRecorder recorder(path);
    for (int k = 0; k < 12; ++k) {
      const Frame f = moving_block(k);
      recorder.add_frame(f.height, f.width, f.rgb);
    }
    recorder.finish();
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find(".gif") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(path));
    return;
  }
  const std::vector<cv::Mat> frames = read_all(path);
  REQUIRE(frames.size() == 12);
  CHECK(frames[0].cols == 160);
  CHECK(near(frames[11], 88, 40, kBlue));
}

TEST_CASE("captions: every frame gets a band below it with its own caption") {
  TempDir dir;
  const std::string path = dir.file("captioned.avi");
  RecorderOptions options;
  options.captions = true;
  EpisodeRecorder recorder(path, options);
  const Frame picture(96, 320, kRed);
  recorder.add_frame(picture.height, picture.width, picture.rgb, "a2c  step 0  return 0.0");
  recorder.add_frame(picture.height, picture.width, picture.rgb,
                     "a2c  step 17  dirt cleaned 12/80 (15.0%)  return 9.4");
  recorder.add_frame(picture.height, picture.width, picture.rgb, "");
  CHECK(recorder.output_height() == 96 + kCaptionHeight);
  CHECK(recorder.output_width() == 320);
  recorder.finish();

  const std::vector<cv::Mat> frames = read_all(path);
  REQUIRE(frames.size() == 3);
  for (const cv::Mat& f : frames) {
    REQUIRE(f.rows == 96 + kCaptionHeight);
    const cv::Vec3b inside = f.at<cv::Vec3b>(48, 160);  // the picture is untouched: red
    CHECK(inside[2] > 200);
    CHECK(inside[1] < 60);
  }
  const int short_text = bright_pixels(frames[0], 96, frames[0].rows);
  const int long_text = bright_pixels(frames[1], 96, frames[1].rows);
  CHECK(short_text > 20);                                    // text is drawn in the band
  CHECK(long_text > short_text);                             // and it is each frame's own
  CHECK(bright_pixels(frames[2], 96, frames[2].rows) == 0);  // an empty caption: a black band
  CHECK(bright_pixels(frames[0], 0, 96) == 0);               // nothing white over the red picture
}

TEST_CASE("captions: a caption without the captions option is refused") {
  TempDir dir;
  EpisodeRecorder recorder(dir.file("plain.gif"));
  const Frame picture(16, 16, kWhite);
  CHECK_THROWS_AS(recorder.add_frame(16, 16, picture.rgb, "step 1"), std::invalid_argument);
  recorder.add_frame(16, 16, picture.rgb);
  CHECK(recorder.output_height() == 16);
}

}  // namespace svc::record::test
