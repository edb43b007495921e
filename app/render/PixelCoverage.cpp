#include "PixelCoverage.h"

#include <algorithm>

namespace primservo {
namespace {

/// A convex polygon of at most 4 + 4 vertices (a rectangle clipped by ≤ 4 lines).
struct Polygon {
  std::array<std::array<double, 2>, 12> p;
  int n = 0;
};

Polygon rectangle(double u0, double u1, double v0, double v1) {
  Polygon r;
  r.p[0] = {u0, v0}, r.p[1] = {u1, v0}, r.p[2] = {u1, v1}, r.p[3] = {u0, v1};
  r.n = 4;
  return r;
}

/// Keeps the part of `in` where h >= 0 (one Sutherland–Hodgman pass).
Polygon clip(const Polygon &in, const HalfPlane &h) {
  Polygon out;
  for (int k = 0; k < in.n; ++k) {
    const auto &p = in.p[k], &q = in.p[(k + 1) % in.n];
    const double fp = h.at(p[0], p[1]), fq = h.at(q[0], q[1]);
    if (fp >= 0) out.p[out.n++] = p;
    if ((fp >= 0) != (fq >= 0)) {
      const double t = fp / (fp - fq);
      out.p[out.n++] = {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])};
    }
  }
  return out;
}

}  // namespace

PixelCover coverPixel(double u, double v, const HalfPlane *planes, int count) {
  // Local coordinates about the pixel centre keep the products small and exact.
  Polygon poly = rectangle(-0.5, 0.5, -0.5, 0.5);
  for (int k = 0; k < count && poly.n > 0; ++k) {
    const HalfPlane local{planes[k].a, planes[k].b, planes[k].at(u, v)};
    poly = clip(poly, local);
  }
  PixelCover cover;
  cover.u = u, cover.v = v;
  double area2 = 0, cu = 0, cv = 0;  // twice the signed area; centroid sums
  for (int k = 0; k < poly.n; ++k) {
    const auto &p = poly.p[k], &q = poly.p[(k + 1) % poly.n];
    const double cross = p[0] * q[1] - q[0] * p[1];
    area2 += cross;
    cu += (p[0] + q[0]) * cross;
    cv += (p[1] + q[1]) * cross;
  }
  if (area2 <= 0) return cover;
  cover.fraction = std::min(1.0, 0.5 * area2);
  cover.u = u + cu / (3 * area2);
  cover.v = v + cv / (3 * area2);
  return cover;
}

bool clippedExtent(double u0, double u1, double v0, double v1, const HalfPlane *planes, int count,
                   double &u_min, double &u_max) {
  Polygon poly = rectangle(u0, u1, v0, v1);
  for (int k = 0; k < count && poly.n > 0; ++k) poly = clip(poly, planes[k]);
  if (poly.n == 0) return false;
  u_min = u_max = poly.p[0][0];
  for (int k = 1; k < poly.n; ++k) u_min = std::min(u_min, poly.p[k][0]), u_max = std::max(u_max, poly.p[k][0]);
  return true;
}

}  // namespace primservo
