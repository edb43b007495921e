#include "PixelLines.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>

#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {

LineDistance::LineDistance(const vpCameraParameters &cam, const ImageLine &l)
    : c_(std::cos(l.theta) / cam.get_px()), s_(std::sin(l.theta) / cam.get_py()), norm_(std::hypot(c_, s_)),
      u0_(cam.get_u0()), v0_(cam.get_v0()), rho_(l.rho) {}

double LineDistance::operator()(const vpImagePoint &p) const {
  return std::fabs(c_ * (p.get_u() - u0_) + s_ * (p.get_v() - v0_) - rho_) / norm_;
}

double pixelDistance(const vpCameraParameters &cam, const ImageLine &l, const vpImagePoint &p) {
  return LineDistance(cam, l)(p);
}

vpImagePoint linePoint(const vpCameraParameters &cam, const ImageLine &l, double t) {
  // Point of x cos θ + y sin θ = ρ at abscissa t along the line.
  const double x = l.rho * std::cos(l.theta) - t * std::sin(l.theta), y = l.rho * std::sin(l.theta) + t * std::cos(l.theta);
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, x, y, ip);
  return ip;
}

ImageLine lineThrough(const vpCameraParameters &cam, const vpImagePoint &a, const vpImagePoint &b) {
  double xa = 0, ya = 0, xb = 0, yb = 0;
  vpPixelMeterConversion::convertPoint(cam, a, xa, ya);
  vpPixelMeterConversion::convertPoint(cam, b, xb, yb);
  ImageLine l;
  l.theta = std::atan2(xb - xa, -(yb - ya));  // the normal (−dy, dx)
  l.rho = xa * std::cos(l.theta) + ya * std::sin(l.theta);
  return l;
}

std::array<vpImagePoint, 2> projectOnLine(const vpCameraParameters &cam, const ImageLine &line, const vpImagePoint &a,
                                          const vpImagePoint &b) {
  // The line in pixels: c u + s v = d with (c, s) = (cos θ / px, sin θ / py).
  const double c = std::cos(line.theta) / cam.get_px(), s = std::sin(line.theta) / cam.get_py();
  const double d = line.rho + c * cam.get_u0() + s * cam.get_v0();
  const double n2 = c * c + s * s;
  std::array<vpImagePoint, 2> out;
  const vpImagePoint *ends[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    const double f = (c * ends[i]->get_u() + s * ends[i]->get_v() - d) / n2;
    out[i].set_uv(ends[i]->get_u() - f * c, ends[i]->get_v() - f * s);
  }
  return out;
}

double lineGap(const vpCameraParameters &cam, const ImageLine &from, const ImageLine &to,
               const std::array<vpImagePoint, 2> &segment) {
  const auto ends = projectOnLine(cam, to, segment[0], segment[1]);
  return std::max(pixelDistance(cam, from, ends[0]), pixelDistance(cam, from, ends[1]));
}

size_t support(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
               double near_px) {
  const LineDistance to(cam, line);
  return static_cast<size_t>(
      std::count_if(points.begin(), points.end(), [&](const vpImagePoint &p) { return to(p) <= near_px; }));
}

double medianDistance(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
                      std::vector<double> &buffer) {
  const LineDistance to(cam, line);
  buffer.clear();
  for (const auto &p : points) buffer.push_back(to(p));
  return medianInPlace(buffer);
}

namespace {

/// The abscissa of a pixel along a line, in pixels: along its direction
/// (−sin θ / px, cos θ / py), normalised.
class Abscissa {
 public:
  Abscissa(const vpCameraParameters &cam, const ImageLine &line)
      : du_(-std::sin(line.theta) / cam.get_px()), dv_(std::cos(line.theta) / cam.get_py()), norm_(std::hypot(du_, dv_)) {}
  double operator()(const vpImagePoint &p) const { return (p.get_u() * du_ + p.get_v() * dv_) / norm_; }

 private:
  double du_, dv_, norm_;
};

}  // namespace

std::array<vpImagePoint, 2> extentAlong(const vpCameraParameters &cam, const ImageLine &line,
                                        const std::vector<vpImagePoint> &points) {
  if (points.empty()) return {};
  const Abscissa along(cam, line);
  const auto [first, last] = std::minmax_element(points.begin(), points.end(), [&](const vpImagePoint &a, const vpImagePoint &b) {
    return along(a) < along(b);
  });
  return {*first, *last};
}

PointsOffLine pointsOffLine(const vpCameraParameters &cam, const ImageLine &line, const std::vector<vpImagePoint> &points,
                            double near_px) {
  const LineDistance to(cam, line);
  const Abscissa along(cam, line);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto &p : points)
    if (to(p) <= near_px) lo = std::min(lo, along(p)), hi = std::max(hi, along(p));
  PointsOffLine counts;
  for (const auto &p : points) {
    if (to(p) <= near_px) continue;
    ++counts.off;
    const double t = along(p);
    if (t < lo || t > hi) ++counts.beyond;
  }
  return counts;
}

std::optional<ImageLine> bestSupportedLine(const vpCameraParameters &cam, const std::vector<vpImagePoint> &points,
                                           const ImageLine &near, double near_px, double min_pair_px,
                                           size_t min_points) {
  const size_t n = points.size();
  if (n < min_points) return std::nullopt;
  const size_t stride = std::max<size_t>(1, n * n / 4000);
  std::optional<ImageLine> best;
  size_t best_support = 0;
  double best_gap = INFINITY;
  const std::array<vpImagePoint, 2> ends = extentAlong(cam, near, points);
  for (size_t i = 0; i < n; i += stride)
    for (size_t j = i + 1; j < n; j += stride) {
      if (vpImagePoint::distance(points[i], points[j]) < min_pair_px) continue;
      const ImageLine candidate = lineThrough(cam, points[i], points[j]);
      const size_t supported = support(cam, candidate, points, near_px);
      const double gap = lineGap(cam, near, candidate, ends);
      if (supported > best_support || (supported == best_support && gap < best_gap)) {
        best = candidate;
        best_support = supported;
        best_gap = gap;
      }
    }
  return best;
}

}  // namespace primservo
