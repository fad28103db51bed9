// Helpers for the episode recorder's tests: synthetic RGB frames, a scratch directory, and
// the Pillow check of written GIFs (check_gif.py, run by Debian's python3).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace svc::record::test {

using Rgb = std::array<std::uint8_t, 3>;
// The render colours (docs/world.md, Render) and the palette's grey, in the palette's order (its
// indices 0-6).
inline constexpr Rgb kBlack{0, 0, 0}, kBlue{0, 0, 255}, kGreen{0, 255, 0}, kWhite{255, 255, 255},
    kYellow{255, 255, 0}, kRed{255, 0, 0}, kGrey{128, 128, 128};
inline constexpr std::array<Rgb, 7> kAllColours{kBlack,  kBlue, kGreen, kWhite,
                                                kYellow, kRed,  kGrey};

struct Frame {
  int height = 0;
  int width = 0;
  std::vector<std::uint8_t> rgb;

  Frame(int h, int w, Rgb fill = kBlack);
  Rgb at(int y, int x) const;
  void set(int y, int x, Rgb c);
  void fill_rect(int y, int x, int h, int w, Rgb c);
  // Every pixel of the rectangle a random palette colour (deterministic for a seed).
  void noise_rect(int y, int x, int h, int w, unsigned seed);
};

// A fresh directory under the system's temp dir, removed with everything in it at the end.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

// Collects GIFs and what they should decode to, then checks them all with one Pillow run.
class GifCheck {
 public:
  explicit GifCheck(const TempDir& dir) : dir_(dir) {}
  // `frames` fully composed as a viewer shows them; delays in 1/100 s (empty: not checked).
  void expect(const std::string& gif, const std::vector<Frame>& frames,
              const std::vector<int>& delays = {});
  // Runs check_gif.py; true if every file decodes to exactly its frames.
  bool run();

 private:
  const TempDir& dir_;
  std::string manifest_;
  int count_ = 0;
};

}  // namespace svc::record::test
