// Episode recording (docs/world.md, Render: "An episode can be filmed for people to watch";
// `svc-agent eval ... --record FILE`).
//
// The caller feeds the renders of an episode, raw RGB as svc-server's RENDER_FORMAT_RGB sends
// them, and the recorder writes them as it goes (memory stays one frame, whatever the length).
// The file's extension picks the format:
//   .gif   an animated GIF through giflib (OpenCV 4.6 writes no GIF): looping, a fixed
//          palette (the six render colours of docs/world.md and a grey; every pixel becomes the
//          nearest of them, so the renders come out exact), only the rectangle of each frame that
//          changed is stored, its unchanged pixels transparent. fps above 50 plays at 50: a GIF
//          delay is in 1/100 s and viewers treat delays below 2 as 10.
//   .avi   Motion JPEG through OpenCV's built-in writer: needs no FFmpeg, plays everywhere;
//          lossy, so colours are close, not exact.
//   other  (.mp4, .mkv, ...) OpenCV's VideoWriter with the usual codec of that container, if
//          this OpenCV build has one; the constructor throws, suggesting .gif or .avi, if not.
// Frames wider than max_width are shrunk by an integer factor (nearest neighbour, so the cells
// stay sharp and the colours stay the palette's), in every format. With `captions` every frame
// gets a black band of kCaptionHeight pixels below it with its caption in white (who plays,
// the step, the dirt cleaned so far, the return): black and white are palette colours, so the
// text stays sharp in a GIF.
//
// Zero frames: finish() throws and leaves no file. An empty GIF or video is not a valid file
// to most players, and inventing a frame would show an episode that never happened.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace svc::record {

struct RecorderOptions {
  int fps = 10;           // frames per second of playback; at least 1
  int max_frames = 2000;  // frames after this many are dropped (truncated() tells)
  int max_width = 800;    // wider frames are shrunk by the smallest integer factor that fits
  bool captions = false;  // a caption band below every frame (add_frame's caption)
};

// The height of the caption band, in output pixels.
inline constexpr int kCaptionHeight = 16;

enum class RecordFormat { kGif, kAvi, kVideo };

// The format the recorder would use for this path (by its extension, any case).
RecordFormat record_format_for(const std::string& path);

class EpisodeRecorder {
 public:
  // Opens (creates or truncates) the file now, so a bad path fails before the episode runs.
  // Throws std::invalid_argument for bad options, std::runtime_error naming the path if the
  // file cannot be written or no video codec for its extension is available.
  explicit EpisodeRecorder(std::string path, RecorderOptions options = {});
  // Finishes the file if finish() was not called; errors are reported on stderr, not thrown.
  ~EpisodeRecorder();
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  // One frame, rgb = uint8[height][width][3]. Every frame must have the first frame's size
  // (std::invalid_argument otherwise, as for an rgb of the wrong length); after max_frames
  // frames the rest are dropped. Throws std::runtime_error naming the path on a write error
  // (the recording is then over and the broken file removed), std::logic_error after that or
  // after finish().
  // With options.captions, `caption` is written in the band below the frame (shrunk to fit
  // the width); without, it must be empty (std::invalid_argument).
  void add_frame(int height, int width, std::span<const std::uint8_t> rgb,
                 std::string_view caption = {});

  // Completes and closes the file. Throws std::runtime_error naming the path on a write error
  // or if no frame was added (either way the file is removed). A second call does nothing.
  void finish();

  bool truncated() const;  // frames were dropped for max_frames
  int frames() const;      // frames in the file (at most max_frames)
  int dropped_frames() const;
  // The size the frames are written at (after shrinking, with the caption band); 0 before the
  // first frame.
  int output_width() const;
  int output_height() const;
  const std::string& path() const;
  RecordFormat format() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace svc::record
