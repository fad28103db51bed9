// The animated-GIF writer behind EpisodeRecorder's .gif format: giflib (libgif) encodes, this
// chooses what to store. Internal to svc_record; its tests reach it through the recorder.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "svc/v1/vocabulary.h"

struct GifFileType;

namespace svc::record::detail {

#define SVC_RECORD_COUNT_CELL(constant, name, number, r, g, b, gray) +1

// The global palette: the render colours of svc.proto's cell kinds first, then a grey for
// anything else (foreign pixels land on the nearest of these), then the transparent index.
// The smallest GIF table that holds them: 8 entries for today's six cell kinds, and 3-bit
// indices keep the LZW codes short.
#define SVC_RECORD_CELL_COLOUR(constant, name, number, r, g, b, gray) {r, g, b},
inline constexpr std::array<std::array<std::uint8_t, 3>, 0 SVC_V1_CELLS(SVC_RECORD_COUNT_CELL)>
    kCellColours = {{SVC_V1_CELLS(SVC_RECORD_CELL_COLOUR)}};
#undef SVC_RECORD_CELL_COLOUR
inline constexpr int kOpaqueColours = int(kCellColours.size()) + 1;
inline constexpr int kPaletteBits = std::bit_width(unsigned(kOpaqueColours));
// The last index is never a pixel's colour: in frames after the first it marks "as before",
// so the unchanged parts of the changed rectangle become long runs of one index, which LZW
// packs well.
inline constexpr std::uint8_t kTransparentIndex = (1 << kPaletteBits) - 1;
inline constexpr std::array<std::array<std::uint8_t, 3>, (1 << kPaletteBits)> kPalette = [] {
  std::array<std::array<std::uint8_t, 3>, (1 << kPaletteBits)> palette{};  // unused: black
  for (std::size_t i = 0; i < kCellColours.size(); ++i) palette[i] = kCellColours[i];
  palette[kCellColours.size()] = {128, 128, 128};
  return palette;
}();

// The opaque palette index nearest to (r, g, b) in RGB distance; ties go to the lower index.
std::uint8_t nearest_palette_index(std::uint8_t r, std::uint8_t g, std::uint8_t b);

class GifWriter {
 public:
  // Opens the file (throws std::runtime_error naming it if it cannot).
  explicit GifWriter(std::string path);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  // The first call writes the header (logical screen width x height, palette, loop forever);
  // every call appends one frame of opaque palette indices, width*height of them, row-major,
  // shown for delay_cs hundredths of a second. Only the rectangle that differs from the
  // previous frame is stored, its unchanged pixels transparent over the previous frame, which
  // stays underneath (disposal "do not dispose").
  void add_frame(int width, int height, std::span<const std::uint8_t> indices, int delay_cs);

  // Writes the trailer and closes; throws std::runtime_error naming the file on a write error.
  void finish();

  // Closes without a trailer and deletes the file (nothing useful to keep).
  void discard();

 private:
  void write_header();
  void check(int status, const char* what);
  void close_file();

  std::string path_;
  GifFileType* gif_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> previous_;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace svc::record::detail
