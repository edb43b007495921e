#include "PixelEllipses.h"

#include <algorithm>
#include <cmath>

namespace primservo {

vpImagePoint PixelEllipse::at(double t) const {
  const double x = a * std::cos(t), y = b * std::sin(t);
  vpImagePoint p;
  p.set_uv(u + ce * x - se * y, v + se * x + ce * y);
  return p;
}

double PixelEllipse::parameterOf(const vpImagePoint &p) const {
  const double du = p.get_u() - u, dv = p.get_v() - v;
  const double x = ce * du + se * dv, y = -se * du + ce * dv;
  return std::atan2(y / b, x / a);
}

PixelEllipse toPixels(const vpCameraParameters &cam, const ImageEllipse &e) {
  const double px = cam.get_px(), py = cam.get_py();
  PixelEllipse p;
  p.u = cam.get_u0() + px * e.xc;
  p.v = cam.get_v0() + py * e.yc;
  p.n20 = e.n20 * px * px;
  p.n11 = e.n11 * px * py;
  p.n02 = e.n02 * py * py;
  // Eigen-decomposition of the moment matrix: n_ij = μ_ij / area, semi-axis = 2 sqrt(eigenvalue).
  const double half_gap = std::sqrt(std::pow((p.n20 - p.n02) / 2, 2) + p.n11 * p.n11), mean = (p.n20 + p.n02) / 2;
  const double angle = 0.5 * std::atan2(2 * p.n11, p.n20 - p.n02);
  p.a = 2 * std::sqrt(std::max(0.0, mean + half_gap));
  p.b = 2 * std::sqrt(std::max(0.0, mean - half_gap));
  p.ce = std::cos(angle);
  p.se = std::sin(angle);
  return p;
}

double pixelDistance(const PixelEllipse &e, const vpImagePoint &p) {
  const double du = p.get_u() - e.u, dv = p.get_v() - e.v;
  const double det = e.n20 * e.n02 - e.n11 * e.n11;
  if (!(det > 0)) return INFINITY;
  const double q = (e.n02 * du * du - 2 * e.n11 * du * dv + e.n20 * dv * dv) / det;  // (p − c)ᵀ Σ⁻¹ (p − c), 4 on it
  if (!(q > 0)) return INFINITY;
  return std::hypot(du, dv) * std::fabs(1 - 2 / std::sqrt(q));
}

double largestGap(const PixelEllipse &e, const std::vector<vpImagePoint> &points) {
  if (points.size() < 2) return 2 * M_PI;
  std::vector<double> t;
  t.reserve(points.size());
  for (const auto &p : points) t.push_back(e.parameterOf(p));
  std::sort(t.begin(), t.end());
  double gap = t.front() + 2 * M_PI - t.back();
  for (size_t i = 1; i < t.size(); ++i) gap = std::max(gap, t[i] - t[i - 1]);
  return gap;
}

}  // namespace primservo
