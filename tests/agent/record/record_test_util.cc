#include "record_test_util.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>

namespace svc::record::test {

Frame::Frame(int h, int w, Rgb fill) : height(h), width(w), rgb(std::size_t(h) * w * 3) {
  fill_rect(0, 0, h, w, fill);
}

Rgb Frame::at(int y, int x) const {
  const std::size_t i = (std::size_t(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Frame::set(int y, int x, Rgb c) {
  const std::size_t i = (std::size_t(y) * width + x) * 3;
  rgb[i] = c[0];
  rgb[i + 1] = c[1];
  rgb[i + 2] = c[2];
}

void Frame::fill_rect(int y, int x, int h, int w, Rgb c) {
  for (int r = y; r < y + h; ++r)
    for (int col = x; col < x + w; ++col) set(r, col, c);
}

void Frame::noise_rect(int y, int x, int h, int w, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, int(kAllColours.size()) - 1);
  for (int r = y; r < y + h; ++r)
    for (int col = x; col < x + w; ++col) set(r, col, kAllColours[pick(rng)]);
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  dir_ = std::filesystem::temp_directory_path() /
         ("svc_record_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void GifCheck::expect(const std::string& gif, const std::vector<Frame>& frames,
                      const std::vector<int>& delays) {
  if (frames.empty()) throw std::invalid_argument("GifCheck: no frames");
  const std::string raw = dir_.file("expected_" + std::to_string(count_++) + ".raw");
  std::ofstream out(raw, std::ios::binary);
  for (const Frame& f : frames)
    out.write(reinterpret_cast<const char*>(f.rgb.data()), std::streamsize(f.rgb.size()));
  if (!out) throw std::runtime_error("GifCheck: cannot write " + raw);
  std::string delay_list = delays.empty() ? "-" : "";
  for (std::size_t i = 0; i < delays.size(); ++i) {
    if (i > 0) delay_list += ',';
    delay_list += std::to_string(delays[i]);
  }
  manifest_ += gif + "\t" + raw + "\t" + std::to_string(frames.size()) + "\t" +
               std::to_string(frames[0].width) + "\t" + std::to_string(frames[0].height) + "\t" +
               delay_list + "\n";
}

bool GifCheck::run() {
  const std::string manifest = dir_.file("manifest_" + std::to_string(count_) + ".tsv");
  std::ofstream(manifest) << manifest_;
  // Paths from CMake: Debian's python3 (it has python3-pil) and the script beside this file.
  const std::string command =
      std::string("'") + SVC_RECORD_PYTHON + "' '" + SVC_RECORD_CHECK_GIF + "' '" + manifest + "'";
  return std::system(command.c_str()) == 0;
}

}  // namespace svc::record::test
