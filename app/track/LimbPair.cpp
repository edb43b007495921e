#include "LimbPair.h"

#include <algorithm>
#include <cmath>

namespace primservo {
namespace {

constexpr int kSamples = 16;         // points along the facing part where the two sides are read
constexpr double kSideOffsetPx = 3;  // how far from each edge its two sides are read

struct Segment {
  double au, av, du, dv, length;  // start, unit direction, length
};

Segment segmentOf(const DetectedLine &l) {
  const double du = l.b.get_u() - l.a.get_u(), dv = l.b.get_v() - l.a.get_v(), n = std::hypot(du, dv);
  return {l.a.get_u(), l.a.get_v(), n > 0 ? du / n : 1, n > 0 ? dv / n : 0, n};
}

/// The interval of `s` (abscissae along it) that faces `other`: `other`'s ends projected on `s`.
std::pair<double, double> facingInterval(const Segment &s, const DetectedLine &other) {
  auto along = [&](const vpImagePoint &p) { return (p.get_u() - s.au) * s.du + (p.get_v() - s.av) * s.dv; };
  double lo = along(other.a), hi = along(other.b);
  if (lo > hi) std::swap(lo, hi);
  return {std::max(lo, 0.0), std::min(hi, s.length)};
}

/// Signed distance from (u, v) to the segment's line (pixels; the sign tells the side).
double side(const Segment &s, double u, double v) { return -(u - s.au) * s.dv + (v - s.av) * s.du; }

double grey(const vpImage<unsigned char> &I, double u, double v) {
  const int j = static_cast<int>(std::lround(u)), i = static_cast<int>(std::lround(v));
  if (i < 0 || j < 0 || i >= static_cast<int>(I.getHeight()) || j >= static_cast<int>(I.getWidth())) return NAN;
  return I[i][j];
}

}  // namespace

double facingFraction(const DetectedLine &l1, const DetectedLine &l2) {
  const Segment s1 = segmentOf(l1), s2 = segmentOf(l2);
  const auto [lo, hi] = facingInterval(s1, l2);
  const double shorter = std::min(s1.length, s2.length);
  return shorter > 0 ? std::max(0.0, hi - lo) / shorter : 0;
}

bool sameInsideContrast(const vpImage<unsigned char> &I, const DetectedLine &l1, const DetectedLine &l2,
                        double min_contrast) {
  const DetectedLine *lines[2] = {&l1, &l2};
  double contrast[2];
  for (int k = 0; k < 2; ++k) {
    const Segment s = segmentOf(*lines[k]);
    const DetectedLine &other = *lines[1 - k];
    const auto [lo, hi] = facingInterval(s, other);
    if (hi - lo < 1) return false;
    // The inside is the side the other edge's middle lies on.
    const double mu = 0.5 * (other.a.get_u() + other.b.get_u()), mv = 0.5 * (other.a.get_v() + other.b.get_v());
    const double inward = side(s, mu, mv) > 0 ? 1 : -1;
    const double nu = -s.dv * inward, nv = s.du * inward;  // unit normal towards the inside
    double sum = 0;
    int count = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double t = lo + (hi - lo) * (i + 0.5) / kSamples, u = s.au + t * s.du, v = s.av + t * s.dv;
      const double in = grey(I, u + kSideOffsetPx * nu, v + kSideOffsetPx * nv);
      const double out = grey(I, u - kSideOffsetPx * nu, v - kSideOffsetPx * nv);
      if (std::isfinite(in) && std::isfinite(out)) sum += in - out, ++count;
    }
    if (count < kSamples / 2) return false;
    contrast[k] = sum / count;
  }
  return (contrast[0] >= min_contrast && contrast[1] >= min_contrast) ||
         (contrast[0] <= -min_contrast && contrast[1] <= -min_contrast);
}

bool liesBetween(const DetectedLine &l1, const DetectedLine &l2, double u, double v) {
  const Segment s1 = segmentOf(l1), s2 = segmentOf(l2);
  const auto [lo, hi] = facingInterval(s1, l2);
  const double t = (u - s1.au) * s1.du + (v - s1.av) * s1.dv;
  if (t < lo || t > hi) return false;
  // On the other edge's side of the first, and on the first's side of the other.
  const double m2u = 0.5 * (l2.a.get_u() + l2.b.get_u()), m2v = 0.5 * (l2.a.get_v() + l2.b.get_v());
  const double m1u = 0.5 * (l1.a.get_u() + l1.b.get_u()), m1v = 0.5 * (l1.a.get_v() + l1.b.get_v());
  return side(s1, u, v) * side(s1, m2u, m2v) > 0 && side(s2, u, v) * side(s2, m1u, m1v) > 0;
}

}  // namespace primservo
