#include "png_codec.h"

#include <png.h>

#include "svc/sim/error.h"

namespace svc::sim {
namespace {

// png_image_free on every way out.
struct ImageGuard {
  png_image* image;
  ~ImageGuard() { png_image_free(image); }
};

}  // namespace

std::string encode_rgb_png(int height, int width, const std::uint8_t* rgb) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  // The first call measures, the second writes.
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb, 0, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, rgb, 0, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
  }
  out.resize(size);
  return out;
}

Image decode_rgb_png(std::string_view bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ImageGuard guard{&image};
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    throw MapError(std::string("the PNG cannot be decoded: ") + image.message);
  }
  image.format = PNG_FORMAT_RGB;
  Image out{static_cast<int>(image.height), static_cast<int>(image.width), {}};
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  // A black background for transparent pixels, whatever the buffer held.
  const png_color black{0, 0, 0};
  if (!png_image_finish_read(&image, &black, out.rgb.data(), 0, nullptr)) {
    throw MapError(std::string("the PNG cannot be decoded (truncated or corrupt): ") +
                   image.message);
  }
  return out;
}

}  // namespace svc::sim
