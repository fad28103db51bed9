#include "svc/record/episode_recorder.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "gif_writer.h"

namespace svc::record {
namespace {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string size_text(int height, int width) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// Writes `text` in white, left-aligned, into the black band of rows [top, top + kCaptionHeight)
// of an RGB frame, the type scaled down to fit the width. Hershey's stroke font with 8-
// connected lines and no anti-aliasing, so every pixel is black or white.
void draw_caption(std::uint8_t* rgb, int height, int width, int top, std::string_view text) {
  cv::Mat frame(height, width, CV_8UC3, rgb);
  cv::Mat band = frame(cv::Rect(0, top, width, kCaptionHeight));
  band.setTo(cv::Scalar(0, 0, 0));
  const std::string line(text);
  constexpr int font = cv::FONT_HERSHEY_PLAIN;
  int baseline = 0;
  const cv::Size at_one = cv::getTextSize(line, font, 1.0, 1, &baseline);
  const double scale = std::min(1.0, double(width - 4) / std::max(1, at_one.width));
  const int text_height = int(at_one.height * scale);
  cv::putText(band, line, cv::Point(2, (kCaptionHeight + text_height) / 2), font, scale,
              cv::Scalar(255, 255, 255), 1, cv::LINE_8);
}

// The codec a container is usually paired with; 'mp4v' (MPEG-4 part 2) is the one FFmpeg
// builds always have an encoder for, unlike H.264.
int fourcc_for(const std::string& ext) {
  if (ext == ".webm") return cv::VideoWriter::fourcc('V', 'P', '8', '0');
  if (ext == ".mkv") return cv::VideoWriter::fourcc('X', 'V', 'I', 'D');
  return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
}

}  // namespace

RecordFormat record_format_for(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == ".gif") return RecordFormat::kGif;
  if (ext == ".avi") return RecordFormat::kAvi;
  return RecordFormat::kVideo;
}

struct EpisodeRecorder::Impl {
  std::string path;
  RecorderOptions options;
  RecordFormat format = RecordFormat::kGif;
  bool finished = false;
  int frames = 0;
  int dropped = 0;
  int in_height = 0, in_width = 0;    // the first frame's size, as given
  int out_height = 0, out_width = 0;  // as written
  int factor = 1;                     // in = out * factor (up to the remainder cut off)
  int picture_height = 0;             // out_height without the caption band

  std::optional<detail::GifWriter> gif;
  std::vector<std::uint8_t> indices;
  std::vector<std::uint8_t> shrunk;  // the shrunk (or captioned) RGB frame

  cv::VideoWriter video;
  cv::Mat bgr;

  // Opens the video writer for frames of `size`. The built-in MJPEG backend for .avi so that
  // it works without FFmpeg; FFmpeg for the rest when this OpenCV has it (its codecs are the
  // ones a user means by .mp4), else whatever backend it has.
  bool open_video(cv::VideoWriter& writer, cv::Size size) const {
    if (format == RecordFormat::kAvi)
      return writer.open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         options.fps, size, true);
    const int fourcc = fourcc_for(lowercase_extension(path));
    // Not CAP_ANY when FFmpeg is there: the other backends would take an unknown extension
    // as a GStreamer pipeline or an image-sequence pattern, and fill stderr with errors.
    const int backend =
        cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
    return writer.open(path, backend, fourcc, options.fps, size, true);
  }

  // The delay of GIF frame k in 1/100 s: differences of rounded frame times, so the total
  // stays exact when 100 / fps is not an integer (30 fps: 3, 4, 3, 3, 4, 3, ...). At least 2,
  // as viewers stretch shorter delays to 10.
  int gif_delay(int k) const {
    const auto at = [this](long long frame) {
      return (200 * frame + options.fps) / (2LL * options.fps);
    };
    return std::max(2, int(at(k + 1) - at(k)));
  }

  void remove_file() const {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

EpisodeRecorder::EpisodeRecorder(std::string path, RecorderOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = std::move(path);
  s.options = options;
  if (s.path.empty()) throw std::invalid_argument("episode recording: empty file name");
  if (options.fps < 1 || options.max_frames < 1 || options.max_width < 1)
    throw std::invalid_argument("episode recording to '" + s.path +
                                "': fps, max_frames and max_width must be at least 1");
  s.format = record_format_for(s.path);
  if (s.format == RecordFormat::kGif) {
    s.gif.emplace(s.path);
    return;
  }
  // Fail now rather than after the episode: first that the file can be created at all (a
  // plain message for a bad directory), then that a writer for this extension exists, by
  // opening one at a stand-in size (the real one opens at the first frame's size).
  {
    std::ofstream touch(s.path, std::ios::binary | std::ios::trunc);
    if (!touch) throw std::runtime_error("cannot create the video file '" + s.path + "'");
  }
  cv::VideoWriter probe;
  const bool ok = s.open_video(probe, cv::Size(64, 64));
  probe.release();
  if (!ok) {
    s.remove_file();
    throw std::runtime_error("cannot record video to '" + s.path +
                             "': this OpenCV has no writer for that extension; record to a "
                             ".gif or .avi file instead");
  }
}

EpisodeRecorder::~EpisodeRecorder() {
  if (!impl_ || impl_->finished) return;
  try {
    finish();
  } catch (const std::exception& e) {
    // A destructor may run during unwinding: report, never throw.
    std::cerr << "svc-record: " << e.what() << "\n";
  }
}

void EpisodeRecorder::add_frame(int height, int width, std::span<const std::uint8_t> rgb,
                                std::string_view caption) {
  Impl& s = *impl_;
  if (s.finished)
    throw std::logic_error("episode recording to '" + s.path +
                           "': add_frame after finish() or a write error");
  if (height <= 0 || width <= 0)
    throw std::invalid_argument("episode recording to '" + s.path + "': bad frame size " +
                                size_text(height, width));
  if (rgb.size() != std::size_t(height) * width * 3)
    throw std::invalid_argument("episode recording to '" + s.path + "': a " +
                                size_text(height, width) + " RGB frame needs " +
                                std::to_string(std::size_t(height) * width * 3) + " bytes, got " +
                                std::to_string(rgb.size()));
  if (!s.options.captions && !caption.empty())
    throw std::invalid_argument("episode recording to '" + s.path +
                                "': a caption without RecorderOptions::captions");
  if (s.frames > 0 || s.dropped > 0) {
    if (height != s.in_height || width != s.in_width)
      throw std::invalid_argument("episode recording to '" + s.path + "': frame " +
                                  std::to_string(s.frames + s.dropped) + " is " +
                                  size_text(height, width) + ", the first frame was " +
                                  size_text(s.in_height, s.in_width));
  } else {
    s.in_height = height;
    s.in_width = width;
    s.factor = (width + s.options.max_width - 1) / s.options.max_width;
    s.out_width = std::max(1, width / s.factor);
    s.picture_height = std::max(1, height / s.factor);
    s.out_height = s.picture_height + (s.options.captions ? kCaptionHeight : 0);
  }
  if (s.frames >= s.options.max_frames) {
    ++s.dropped;
    return;
  }

  // Nearest neighbour from the middle of each factor x factor block, so a cell's border
  // pixels (if a render ever draws any) do not decide its colour.
  std::span<const std::uint8_t> frame = rgb;
  if (s.factor > 1 || s.options.captions) {
    const int f = s.factor;
    s.shrunk.resize(std::size_t(s.out_height) * s.out_width * 3);
    for (int y = 0; y < s.picture_height; ++y) {
      const int sy = std::min(height - 1, y * f + f / 2);
      for (int x = 0; x < s.out_width; ++x) {
        const int sx = std::min(width - 1, x * f + f / 2);
        const std::uint8_t* from = rgb.data() + (std::size_t(sy) * width + sx) * 3;
        std::uint8_t* to = s.shrunk.data() + (std::size_t(y) * s.out_width + x) * 3;
        to[0] = from[0];
        to[1] = from[1];
        to[2] = from[2];
      }
    }
    if (s.options.captions)
      draw_caption(s.shrunk.data(), s.out_height, s.out_width, s.picture_height, caption);
    frame = s.shrunk;
  }

  if (s.format == RecordFormat::kGif) {
    const std::size_t n = std::size_t(s.out_height) * s.out_width;
    s.indices.resize(n);
    // Renders are long runs of one colour: remember the last lookup.
    std::uint32_t last_rgb = 0xFFFFFFFF;
    std::uint8_t last_index = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = frame.data() + i * 3;
      const std::uint32_t key = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
      if (key != last_rgb) {
        last_rgb = key;
        last_index = detail::nearest_palette_index(p[0], p[1], p[2]);
      }
      s.indices[i] = last_index;
    }
    try {
      s.gif->add_frame(s.out_width, s.out_height, s.indices, s.gif_delay(s.frames));
    } catch (...) {
      // A write error (a full disk): the file is broken from here on, so give up on it.
      s.finished = true;
      s.gif->discard();
      throw;
    }
  } else {
    if (!s.video.isOpened() && !s.open_video(s.video, cv::Size(s.out_width, s.out_height)))
      throw std::runtime_error("cannot open the video file '" + s.path + "' for " +
                               size_text(s.out_height, s.out_width) +
                               " frames; record to a .gif or .avi file instead");
    const cv::Mat view(s.out_height, s.out_width, CV_8UC3, const_cast<std::uint8_t*>(frame.data()));
    cv::cvtColor(view, s.bgr, cv::COLOR_RGB2BGR);
    s.video.write(s.bgr);
  }
  ++s.frames;
}

void EpisodeRecorder::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.finished = true;
  if (s.frames == 0) {
    if (s.gif) s.gif->discard();
    s.video.release();
    s.remove_file();
    throw std::runtime_error("episode recording to '" + s.path +
                             "': no frames were added, so no file was written");
  }
  if (s.gif) {
    try {
      s.gif->finish();
    } catch (...) {
      s.gif->discard();
      throw;
    }
    return;
  }
  s.video.release();
  // VideoWriter reports no write errors; an empty or missing file is the one sign left.
  std::error_code error;
  const auto bytes = std::filesystem::file_size(s.path, error);
  if (error || bytes == 0)
    throw std::runtime_error("error writing the video file '" + s.path + "'");
}

bool EpisodeRecorder::truncated() const {
  return impl_->dropped > 0;
}
int EpisodeRecorder::frames() const {
  return impl_->frames;
}
int EpisodeRecorder::dropped_frames() const {
  return impl_->dropped;
}
int EpisodeRecorder::output_width() const {
  return impl_->out_width;
}
int EpisodeRecorder::output_height() const {
  return impl_->out_height;
}
const std::string& EpisodeRecorder::path() const {
  return impl_->path;
}
RecordFormat EpisodeRecorder::format() const {
  return impl_->format;
}

}  // namespace svc::record
