#include "gif_writer.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace svc::record::detail {
namespace {

// LZW codes are at most 12 bits, so the table holds 4096 codes (GIF89a, appendix F).
constexpr int kMaxCodeBits = 12;
constexpr int kMaxCodes = 1 << kMaxCodeBits;

// Packs variable-width codes least significant bit first, as GIF's LZW stream is.
class BitPacker {
 public:
  void put(int code, int width) {
    buffer_ |= std::uint32_t(code) << bits_;
    bits_ += width;
    while (bits_ >= 8) {
      bytes_.push_back(std::uint8_t(buffer_ & 0xFF));
      buffer_ >>= 8;
      bits_ -= 8;
    }
  }
  std::vector<std::uint8_t> take() {
    if (bits_ > 0) bytes_.push_back(std::uint8_t(buffer_ & 0xFF));
    buffer_ = 0;
    bits_ = 0;
    return std::move(bytes_);
  }

 private:
  std::uint32_t buffer_ = 0;  // < 2^(7+12) bits pending: fits
  int bits_ = 0;
  std::vector<std::uint8_t> bytes_;
};

void put_u16(std::ofstream& out, int value) {
  const char bytes[2] = {char(value & 0xFF), char((value >> 8) & 0xFF)};
  out.write(bytes, 2);
}

void put_u8(std::ofstream& out, int value) {
  out.put(char(value & 0xFF));
}

}  // namespace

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

std::vector<std::uint8_t> lzw_encode(std::span<const std::uint8_t> indices, int min_code_size) {
  const int clear_code = 1 << min_code_size;
  const int end_code = clear_code + 1;
  const int first_free = clear_code + 2;
  const int alphabet = clear_code;
  // The string table as a trie: child[code * alphabet + index] is the code of string(code)
  // followed by index, 0 for none (0 is a single-index code, never anyone's child). With 8
  // indices that is 64 KiB, cheaper than hashing.
  std::vector<std::uint16_t> child(std::size_t(kMaxCodes) * alphabet, 0);
  BitPacker bits;
  int width = min_code_size + 1;
  int next_code = first_free;
  bits.put(clear_code, width);
  if (indices.empty()) {
    bits.put(end_code, width);
    return bits.take();
  }
  int prefix = indices[0];
  for (std::size_t i = 1; i < indices.size(); ++i) {
    const int index = indices[i];
    std::uint16_t& slot = child[std::size_t(prefix) * alphabet + index];
    if (slot != 0) {
      prefix = slot;
      continue;
    }
    bits.put(prefix, width);
    if (next_code < kMaxCodes) {
      slot = std::uint16_t(next_code++);
      // The decoder builds its table one code behind us: when it reads our next code it has
      // next_code - 1 entries, and it widens once that count reaches 2^width. So we widen
      // when next_code passes 2^width, not when it reaches it.
      if (next_code > (1 << width) && width < kMaxCodeBits) ++width;
    } else {
      // Table full: start over rather than keep coding with a frozen table, which adapts
      // badly as the picture changes down the frame. The clear code goes at the current
      // (12-bit) width; the decoder is at 12 bits too.
      bits.put(clear_code, width);
      std::fill(child.begin(), child.end(), std::uint16_t(0));
      width = min_code_size + 1;
      next_code = first_free;
    }
    prefix = index;
  }
  bits.put(prefix, width);
  // After reading that last code the decoder adds its entry and may widen before it reads the
  // end code: follow it, or the end code is read one bit short.
  if (next_code + 1 > (1 << width) && width < kMaxCodeBits) ++width;
  bits.put(end_code, width);
  return bits.take();
}

GifWriter::GifWriter(std::string path) : path_(std::move(path)) {
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot create the GIF file '" + path_ + "'");
}

void GifWriter::write_header() {
  out_.write("GIF89a", 6);
  // Logical screen descriptor: size, then a global colour table of 2^kPaletteBits entries
  // (flag 0x80, 8 bits a primary 0x70, size field kPaletteBits - 1), background index 0.
  put_u16(out_, width_);
  put_u16(out_, height_);
  put_u8(out_, 0x80 | 0x70 | (kPaletteBits - 1));
  put_u8(out_, 0);
  put_u8(out_, 0);
  for (const auto& colour : kPalette)
    for (std::uint8_t channel : colour) put_u8(out_, channel);
  // NETSCAPE2.0 application extension: loop count 0 = forever. Without it most viewers play
  // the episode once and stop on the last frame.
  put_u8(out_, 0x21);
  put_u8(out_, 0xFF);
  put_u8(out_, 11);
  out_.write("NETSCAPE2.0", 11);
  put_u8(out_, 3);
  put_u8(out_, 1);
  put_u16(out_, 0);
  put_u8(out_, 0);
}

void GifWriter::add_frame(int width, int height, std::span<const std::uint8_t> indices,
                          int delay_cs) {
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

  // Graphic control extension: disposal 1 (leave this frame for the next to draw on), the
  // delay, and after the first frame the transparent index (the first must paint everything).
  put_u8(out_, 0x21);
  put_u8(out_, 0xF9);
  put_u8(out_, 4);
  put_u8(out_, (1 << 2) | (first ? 0 : 1));
  put_u16(out_, std::clamp(delay_cs, 0, 0xFFFF));
  put_u8(out_, first ? 0 : kTransparentIndex);
  put_u8(out_, 0);
  // Image descriptor: the rectangle, no local colour table, not interlaced.
  put_u8(out_, 0x2C);
  put_u16(out_, left);
  put_u16(out_, top);
  put_u16(out_, rect_width);
  put_u16(out_, rect_height);
  put_u8(out_, 0);
  // The LZW minimum code size (at least 2 by the spec), then the codes in sub-blocks of at
  // most 255 bytes, each after its length, and an empty block to end.
  put_u8(out_, kPaletteBits);
  const std::vector<std::uint8_t> data = lzw_encode(scratch_, kPaletteBits);
  for (std::size_t at = 0; at < data.size(); at += 255) {
    const std::size_t n = std::min<std::size_t>(255, data.size() - at);
    put_u8(out_, int(n));
    out_.write(reinterpret_cast<const char*>(data.data() + at), std::streamsize(n));
  }
  put_u8(out_, 0);
  check("writing a frame to");

  previous_.assign(indices.begin(), indices.end());
}

void GifWriter::finish() {
  put_u8(out_, 0x3B);
  out_.flush();
  check("finishing");
  out_.close();
  check("closing");
}

void GifWriter::discard() {
  out_.close();
  std::remove(path_.c_str());
}

void GifWriter::check(const char* what) {
  if (!out_)
    throw std::runtime_error(std::string("error ") + what + " the GIF file '" + path_ + "'");
}

}  // namespace svc::record::detail
