#include "gif_writer.h"

#include <gif_lib.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace svc::record::detail {

std::uint8_t nearest_palette_index(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  int best = 0;
  int best_distance = 1 << 30;
  for (int i = 0; i < kOpaqueColours; ++i) {
    const int dr = int(r) - kPalette[i][0];
    const int dg = int(g) - kPalette[i][1];
    const int db = int(b) - kPalette[i][2];
    const int distance = dr * dr + dg * dg + db * db;
    if (distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return std::uint8_t(best);
}

GifWriter::GifWriter(std::string path) : path_(std::move(path)) {
  int error = 0;
  gif_ = EGifOpenFileName(path_.c_str(), /*TestExistence=*/false, &error);
  if (!gif_) {
    throw std::runtime_error("cannot create the GIF file '" + path_ +
                             "': " + GifErrorString(error));
  }
  EGifSetGifVersion(gif_, /*gif89=*/true);
}

GifWriter::~GifWriter() {
  close_file();
}

void GifWriter::close_file() {
  if (!gif_) return;
  int error = 0;
  EGifCloseFile(gif_, &error);  // frees gif_ whatever the result
  gif_ = nullptr;
}

void GifWriter::write_header() {
  ColorMapObject* palette = GifMakeMapObject(1 << kPaletteBits, nullptr);
  if (!palette) throw std::bad_alloc();
  for (int i = 0; i < (1 << kPaletteBits); ++i)
    palette->Colors[i] = GifColorType{kPalette[i][0], kPalette[i][1], kPalette[i][2]};
  // 8 bits a primary in the palette, background index 0.
  const int status = EGifPutScreenDesc(gif_, width_, height_, 8, 0, palette);
  GifFreeMapObject(palette);
  check(status, "writing the header of");
  // NETSCAPE2.0 application extension: loop count 0 = forever. Without it most viewers play
  // the episode once and stop on the last frame.
  const unsigned char loop[3] = {1, 0, 0};
  check(EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE), "writing the header of");
  check(EGifPutExtensionBlock(gif_, 11, "NETSCAPE2.0"), "writing the header of");
  check(EGifPutExtensionBlock(gif_, 3, loop), "writing the header of");
  check(EGifPutExtensionTrailer(gif_), "writing the header of");
}

void GifWriter::add_frame(int width, int height, std::span<const std::uint8_t> indices,
                          int delay_cs) {
  if (!gif_) throw std::logic_error("GIF file '" + path_ + "' already closed");
  if (width <= 0 || height <= 0 || width > 0xFFFF || height > 0xFFFF)
    throw std::invalid_argument("GIF frame size " + std::to_string(width) + "x" +
                                std::to_string(height) + " out of range");
  if (indices.size() != std::size_t(width) * height)
    throw std::invalid_argument("GIF frame: wrong number of pixels");
  if (previous_.empty()) {
    width_ = width;
    height_ = height;
    write_header();
  } else if (width != width_ || height != height_) {
    throw std::invalid_argument("GIF frame size differs from the first frame's");
  }

  // The rectangle that differs from the previous frame: a render changes by a robot step and
  // the sensor window, so storing only that keeps a long episode's file small.
  int left = 0, top = 0, right = width, bottom = height;  // [left, right) x [top, bottom)
  if (!previous_.empty()) {
    left = width;
    top = height;
    right = 0;
    bottom = 0;
    for (int y = 0; y < height; ++y) {
      const std::uint8_t* now = indices.data() + std::size_t(y) * width;
      const std::uint8_t* before = previous_.data() + std::size_t(y) * width;
      int x0 = 0;
      while (x0 < width && now[x0] == before[x0]) ++x0;
      if (x0 == width) continue;
      int x1 = width;
      while (now[x1 - 1] == before[x1 - 1]) --x1;
      left = std::min(left, x0);
      right = std::max(right, x1);
      top = std::min(top, y);
      bottom = y + 1;
    }
    // Unchanged: still a frame (it carries the delay), of one pixel that is already there.
    if (right == 0) {
      left = top = 0;
      right = bottom = 1;
    }
  }
  const int rect_width = right - left;
  const int rect_height = bottom - top;
  const bool first = previous_.empty();
  scratch_.resize(std::size_t(rect_width) * rect_height);
  for (int y = 0; y < rect_height; ++y) {
    const std::size_t row = std::size_t(top + y) * width + left;
    std::uint8_t* to = scratch_.data() + std::size_t(y) * rect_width;
    for (int x = 0; x < rect_width; ++x)
      to[x] =
          !first && indices[row + x] == previous_[row + x] ? kTransparentIndex : indices[row + x];
  }

  // Graphic control: disposal "do not dispose" (leave this frame for the next to draw on),
  // the delay, and after the first frame the transparent index (the first paints everything).
  GraphicsControlBlock control{};
  control.DisposalMode = DISPOSE_DO_NOT;
  control.UserInputFlag = false;
  control.DelayTime = std::clamp(delay_cs, 0, 0xFFFF);
  control.TransparentColor = first ? NO_TRANSPARENT_COLOR : kTransparentIndex;
  GifByteType extension[4];
  const std::size_t length = EGifGCBToExtension(&control, extension);
  check(EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, int(length), extension),
        "writing a frame to");
  check(EGifPutImageDesc(gif_, left, top, rect_width, rect_height, false, nullptr),
        "writing a frame to");
  for (int y = 0; y < rect_height; ++y)
    check(EGifPutLine(gif_, scratch_.data() + std::size_t(y) * rect_width, rect_width),
          "writing a frame to");

  previous_.assign(indices.begin(), indices.end());
}

void GifWriter::finish() {
  if (!gif_) throw std::logic_error("GIF file '" + path_ + "' already closed");
  int error = 0;
  const int status = EGifCloseFile(gif_, &error);  // writes the trailer, frees gif_
  gif_ = nullptr;
  if (status != GIF_OK)
    throw std::runtime_error("error finishing the GIF file '" + path_ +
                             "': " + GifErrorString(error));
}

void GifWriter::discard() {
  close_file();
  std::remove(path_.c_str());
}

void GifWriter::check(int status, const char* what) {
  if (status != GIF_OK)
    throw std::runtime_error(std::string("error ") + what + " the GIF file '" + path_ +
                             "': " + GifErrorString(gif_ ? gif_->Error : 0));
}

}  // namespace svc::record::detail
