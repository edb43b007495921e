#pragma once
// Seeded Gaussian noise for whole frames: a frame needs width × height
// samples, so they come from a quantile table indexed by 12-bit draws, five
// per 64-bit output of xoshiro256+ (Blackman & Vigna). Same seed, same stream.

#include <array>
#include <cstdint>
#include <vector>

namespace primservo {

class GaussianNoise {
 public:
  static constexpr int kLevelBits = 12;
  static constexpr int kLevels = 1 << kLevelBits;
  static constexpr int kPerDraw = 5;  ///< 12-bit levels per 64-bit draw (the top 60 bits)

  explicit GaussianNoise(std::uint64_t seed);

  /// Φ⁻¹((k + ½) / 4096) for k = 0 … 4095: drawing a level uniformly gives a
  /// standard Gaussian sample quantised to 1/4096 in probability, far finer
  /// than the grey levels an image is rounded to. Built once per process.
  static const std::array<float, kLevels> &quantiles();

  /// Fills `levels` with the next `n` uniformly drawn level indices.
  void drawLevels(std::uint16_t *levels, std::size_t n);

 private:
  std::uint64_t next();
  std::array<std::uint64_t, 4> state_;
  std::uint64_t pending_ = 0;  ///< levels left over from the last draw
  int pending_count_ = 0;
};

}  // namespace primservo
