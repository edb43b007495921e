#include "GaussianNoise.h"

#include <cmath>

namespace primservo {
namespace {

/// SplitMix64, the seeding generator the xoshiro authors recommend.
std::uint64_t splitMix64(std::uint64_t &x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

std::array<float, GaussianNoise::kLevels> buildQuantiles() {
  std::array<float, GaussianNoise::kLevels> table{};
  for (int k = 0; k < GaussianNoise::kLevels; ++k) {
    const double p = (k + 0.5) / GaussianNoise::kLevels;
    double x = 0;
    for (int it = 0; it < 50; ++it) {  // Newton on Φ(x) = p
      const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
      const double step = (cdf - p) / pdf;
      x -= step;
      if (std::fabs(step) < 1e-12) break;
    }
    table[k] = float(x);
  }
  return table;
}

}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed) {
  for (auto &word : state_) word = splitMix64(seed);
}

const std::array<float, GaussianNoise::kLevels> &GaussianNoise::quantiles() {
  static const std::array<float, kLevels> table = buildQuantiles();
  return table;
}

inline std::uint64_t GaussianNoise::next() {
  // xoshiro256+: its lowest bits are its weakest, and the levels use the top 60.
  const std::uint64_t result = state_[0] + state_[3];
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

void GaussianNoise::drawLevels(std::uint16_t *levels, std::size_t n) {
  constexpr std::uint64_t kMask = kLevels - 1;
  std::size_t k = 0;
  for (; pending_count_ > 0 && k < n; --pending_count_, pending_ >>= kLevelBits) levels[k++] = std::uint16_t(pending_ & kMask);
  for (; k + kPerDraw <= n; k += kPerDraw) {
    std::uint64_t bits = next() >> 4;
    for (int d = 0; d < kPerDraw; ++d, bits >>= kLevelBits) levels[k + d] = std::uint16_t(bits & kMask);
  }
  if (k < n) {
    pending_ = next() >> 4;
    pending_count_ = kPerDraw;
    for (; k < n; --pending_count_, pending_ >>= kLevelBits) levels[k++] = std::uint16_t(pending_ & kMask);
  }
}

}  // namespace primservo
