// The renderer's per-row work: the spans of pixels each primitive can touch,
// the ray cast at pixel centres, and the silhouette pixels.
#include <algorithm>
#include <cmath>
#include <limits>

#include "Renderer.h"

namespace primservo {
namespace {

constexpr double kNearDepth = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();
enum CylinderPart { kOuterSide = 0, kInnerSide = 1, kTopDisc = 2, kBottomDisc = 3 };

/// d . v for the ray direction d = (x, y, 1).
inline double rayDot(double x, double y, const Vec3 &v) { return x * v[0] + y * v[1] + v[2]; }

/// Headlight shading from the cosine between the normal and the light.
inline double shade(double n_dot_l) { return Renderer::kAmbient + Renderer::kDiffuse * n_dot_l * n_dot_l; }

}  // namespace

/// Columns a sphere can touch on row i: the contour conic (d.c)^2 = |d|^2 C
/// met with the lines v = i - ½, i, i + ½, widened by a pixel (the contour
/// bulges by less than 1/(8R) px between them).
Renderer::Span Renderer::sphereSpan(const SphereInView &s, int i) const {
  const Span box{s.box.jmin, s.box.jmax};
  if (!s.has_contour) return box;
  double x_lo = kInf, x_hi = -kInf;
  for (double dv : {-0.5, 0.0, 0.5}) {
    const double y = (i + dv - cam_.get_v0()) / cam_.get_py();
    const double k = y * s.c[1] + s.c[2];
    const double a = s.c[0] * s.c[0] - s.C, b = 2 * s.c[0] * k, c = k * k - (y * y + 1) * s.C;
    if (a >= 0) return box;  // not a bounded interval (the sphere reaches the image plane's horizon)
    const double disc = b * b - 4 * a * c;
    if (disc < 0) continue;
    const double root = std::sqrt(disc);
    x_lo = std::min(x_lo, (-b + root) / (2 * a)), x_hi = std::max(x_hi, (-b - root) / (2 * a));
  }
  if (x_lo > x_hi) return s.box.imax - s.box.imin < 4 ? box : Span{};
  const double u_lo = cam_.get_u0() + cam_.get_px() * x_lo, u_hi = cam_.get_u0() + cam_.get_px() * x_hi;
  return {std::max(box.lo, int(std::floor(u_lo)) - 1), std::min(box.hi, int(std::ceil(u_hi)) + 1)};
}

void Renderer::computeSpans() {
  const int H = int(height_), W = int(width_);
  const std::size_t P = primitivesInView();
  spans_.assign(std::size_t(H) * P, Span{});
  for (int i = 0; i < H; ++i) {
    Span *row = P ? &spans_[std::size_t(i) * P] : nullptr;
    Span &all = row_span_[i];
    all = Span{W, -1};
    auto polygonSpan = [&](const PixelBox &box, bool exact, const HalfPlane *planes, int count) {
      if (i < box.imin || i > box.imax || box.jmin > box.jmax) return Span{};
      if (!exact) return Span{box.jmin, box.jmax};
      double u_lo, u_hi;
      if (!clippedExtent(box.jmin - 0.5, box.jmax + 0.5, i - 0.5, i + 0.5, planes, count, u_lo, u_hi)) return Span{};
      return Span{std::max(box.jmin, int(std::floor(u_lo)) - 1), std::min(box.jmax, int(std::ceil(u_hi)) + 1)};
    };
    std::size_t p = 0;
    for (const auto &c : cylinders_) row[p++] = polygonSpan(c.box, c.has_limbs, c.limbs.data(), 2);
    for (const auto &s : spheres_)
      row[p++] = (i < s.box.imin || i > s.box.imax || s.box.jmin > s.box.jmax) ? Span{} : sphereSpan(s, i);
    for (const auto &q : squares_) row[p++] = polygonSpan(q.box, q.has_outline, q.edges.data(), 4);
    for (const auto &h : half_planes_) row[p++] = h.has_outline ? polygonSpan(h.box, true, h.edges.data(), 2) : Span{};
    for (std::size_t k = 0; k < P; ++k)
      if (row[k].lo <= row[k].hi) all.lo = std::min(all.lo, row[k].lo), all.hi = std::max(all.hi, row[k].hi);
    all.lo = std::max(all.lo, 0), all.hi = std::min(all.hi, W - 1);
  }
}

Renderer::Sample Renderer::castRay(double x, double y, const Span *spans, int j) const {
  Sample best;
  best.depth = kInf;
  const double dd = x * x + y * y + 1;  // |d|^2
  auto offer = [&best](double depth, double grey, int id) {
    if (depth > kNearDepth && depth < best.depth) best = Sample{grey, depth, id};
  };
  std::size_t p = 0;
  for (const CylinderInView &c : cylinders_) {
    if (!spans[p++].contains(j)) continue;
    // Side: |t d_perp - p_perp|^2 = r^2 with d_perp = d - (d.a) a:
    // A t^2 - 2 B t + C = 0, A = |d|^2 - (d.a)^2, B = d.p_perp.
    const double da = rayDot(x, y, c.a);
    const double A = dd - da * da;
    const double B = rayDot(x, y, c.p_perp);
    const double disc = B * B - A * c.C;
    // A ray that misses the infinite cylinder misses its end discs too.
    if (disc < 0) continue;
    const double inv_norm_d = 1 / std::sqrt(dd);
    if (A > 1e-12) {
      const double root = std::sqrt(disc);
      const double grey = shade(std::min(1.0, root * inv_norm_d / c.radius));
      const double inv_A = 1 / A;
      const double t_out = (B - root) * inv_A, t_in = (B + root) * inv_A;
      if (std::fabs(t_out * da - c.pa) <= c.half_length) offer(t_out, grey, c.id + kOuterSide);
      if (std::fabs(t_in * da - c.pa) <= c.half_length) offer(t_in, grey, c.id + kInnerSide);
    }
    if (c.closed && std::fabs(da) > 1e-12) {
      const double grey = shade(std::fabs(da) * inv_norm_d);
      const double inv_da = 1 / da;
      for (int sign : {1, -1}) {
        const double t = (c.pa + sign * c.half_length) * inv_da;
        if (t <= kNearDepth || t >= best.depth) continue;
        if (A * t * t - 2 * B * t + c.C <= 0) offer(t, grey, c.id + (sign > 0 ? kTopDisc : kBottomDisc));
      }
    }
  }
  for (const SphereInView &s : spheres_) {
    if (!spans[p++].contains(j)) continue;
    // |t d - c|^2 = r^2  =>  t^2 |d|^2 - 2 t (d.c) + |c|^2 - r^2 = 0
    const double b = rayDot(x, y, s.c);
    const double disc = b * b - dd * s.C;
    if (disc < 0) continue;
    const double root = std::sqrt(disc);
    const double t_near = (b - root) / dd;
    const double t = t_near > kNearDepth ? t_near : (b + root) / dd;
    if (t <= kNearDepth || t >= best.depth) continue;
    // n.l = sqrt(disc) / (r |d|) at both intersections.
    offer(t, shade(std::min(1.0, root / (s.radius * std::sqrt(dd)))), s.id);
  }
  for (const SquareInView &s : squares_) {
    if (!spans[p++].contains(j)) continue;
    const double dn = rayDot(x, y, s.n);
    if (std::fabs(dn) < 1e-12) continue;
    const double t = s.nc / dn;
    if (t <= kNearDepth || t >= best.depth) continue;
    if (std::fabs(t * rayDot(x, y, s.e1) - s.c1) <= s.half_side &&
        std::fabs(t * rayDot(x, y, s.e2) - s.c2) <= s.half_side)
      offer(t, kSquareGrey, s.id);
  }
  for (const HalfPlaneInView &h : half_planes_) {
    if (!spans[p++].contains(j)) continue;
    const double dn = rayDot(x, y, h.n);
    if (std::fabs(dn) < 1e-12) continue;
    const double t = h.nc / dn;
    if (t <= kNearDepth || t >= best.depth) continue;
    if (t * rayDot(x, y, h.s) >= h.cs) offer(t, kSquareGrey, h.id);
  }
  return best;
}

Renderer::Sample Renderer::castPixel(double u, double v, const Span *spans, int j) const {
  return castRay((u - cam_.get_u0()) / cam_.get_px(), (v - cam_.get_v0()) / cam_.get_py(), spans, j);
}

int Renderer::idAt(int i, int j) const {
  return row_span_[i].contains(j) ? ids_[std::size_t(i) * width_ + j] : -1;
}

void Renderer::castPixelCentres(bool background_everywhere) {
  const std::size_t P = primitivesInView();
  for (int i = 0; i < int(height_); ++i) {
    const Span &all = row_span_[i];
    const Span *spans = &spans_[std::size_t(i) * P];
    const double y = (i - cam_.get_v0()) / cam_.get_py();
    for (int j = all.lo; j <= all.hi; ++j) {
      const Sample s = castRay((j - cam_.get_u0()) / cam_.get_px(), y, spans, j);
      const std::size_t k = std::size_t(i) * width_ + j;
      ids_[k] = s.id;
      if (s.id >= 0) frame_[k] = float(s.grey);
      else if (!background_everywhere) frame_[k] = float(settings_.background);
    }
  }
}

/// Pixels whose 3x3 neighbourhood of centres sees more than one surface, and
/// whose four corners do not all see the centre's surface, are crossed by a
/// silhouette (a straight edge through a pixel square separates its corners):
/// their grey level is the box filter of the scene over the square.
void Renderer::resolveSilhouettes() {
  supersampled_ = 0;
  const int W = int(width_), H = int(height_);
  const std::size_t P = primitivesInView();
  for (int i = 0; i < H; ++i) {
    const Span &all = row_span_[i];
    const Span *spans = &spans_[std::size_t(i) * P];
    // Columns where the rows above and below hold valid ids too: a direct 3x3 comparison.
    Span common{std::max(all.lo, 1), std::min(all.hi, W - 2)};
    for (int ii : {i - 1, i + 1})
      if (ii >= 0 && ii < H) common.lo = std::max(common.lo, row_span_[ii].lo), common.hi = std::min(common.hi, row_span_[ii].hi);
    const int *above = i > 0 ? &ids_[std::size_t(i - 1) * W] : nullptr;
    const int *here = &ids_[std::size_t(i) * W];
    const int *below = i + 1 < H ? &ids_[std::size_t(i + 1) * W] : nullptr;
    for (int j = all.lo; j <= all.hi; ++j) {
      const int id = here[j];
      bool uniform = true;
      if (common.contains(j)) {
        uniform = here[j - 1] == id && here[j + 1] == id;
        if (above) uniform = uniform && above[j - 1] == id && above[j] == id && above[j + 1] == id;
        if (below) uniform = uniform && below[j - 1] == id && below[j] == id && below[j + 1] == id;
      } else {
        for (int di = -1; di <= 1 && uniform; ++di) {
          const int ii = i + di;
          if (ii < 0 || ii >= H) continue;
          for (int dj = -1; dj <= 1; ++dj) {
            const int jj = j + dj;
            if (jj >= 0 && jj < W && idAt(ii, jj) != id) {
              uniform = false;
              break;
            }
          }
        }
      }
      if (uniform) continue;
      std::array<Sample, 4> corners;
      bool disagree = false;
      for (int c = 0; c < 4; ++c) {
        corners[c] = castPixel(j + (c & 1 ? 0.5 : -0.5), i + (c & 2 ? 0.5 : -0.5), spans, j);
        disagree = disagree || corners[c].id != id;
      }
      if (!disagree) continue;
      float grey;
      if (!exactCoverage(i, j, id, corners, grey)) {
        grey = supersample(i, j);
        ++supersampled_;
      }
      frame_[std::size_t(i) * W + j] = grey;
    }
  }
}

/// One surface against the background, its edge straight across the pixel:
/// the covered area from the edge line(s), and the surface's grey level at
/// the covered part's centroid (exact where the shading is linear across the
/// pixel, as (n.l)^2 is near a limb).
bool Renderer::exactCoverage(int i, int j, int id, const std::array<Sample, 4> &corners, float &grey) const {
  int surface = id;
  for (const Sample &c : corners) {
    if (c.id < 0) continue;
    if (surface >= 0 && c.id != surface) return false;
    surface = c.id;
  }
  // The 3x3 neighbourhood must see nothing else either.
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj) {
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || jj < 0 || ii >= int(height_) || jj >= int(width_)) continue;
      const int other = idAt(ii, jj);
      if (other >= 0 && other != surface) return false;
    }
  if (surface < 0) return false;
  const std::size_t k = std::size_t(i) * width_ + j;
  const double bg = backgroundAt(k);
  const double px = cam_.get_px(), py = cam_.get_py(), u0 = cam_.get_u0(), v0 = cam_.get_v0();
  auto mix = [&](const PixelCover &cover, double object) {
    grey = float(cover.fraction * object + (1 - cover.fraction) * bg);
    return true;
  };
  for (const CylinderInView &c : cylinders_) {
    if (surface != c.id + kOuterSide) continue;
    if (!c.has_limbs) return false;
    // The background corners must be outside the wedge on one limb's side
    // only (not beyond both, towards the vanishing point of the axis), and
    // the object corners on the side within its length.
    for (int n = 0; n < 4; ++n) {
      const double u = j + (n & 1 ? 0.5 : -0.5), v = i + (n & 2 ? 0.5 : -0.5);
      const bool in1 = c.limbs[0].at(u, v) >= 0, in2 = c.limbs[1].at(u, v) >= 0;
      if (corners[n].id < 0 ? in1 == in2 : !(in1 && in2)) return false;
    }
    const PixelCover cover = coverPixel(j, i, c.limbs.data(), 2);
    const double x = (cover.u - u0) / px, y = (cover.v - v0) / py, dd = x * x + y * y + 1;
    const double da = rayDot(x, y, c.a), B = rayDot(x, y, c.p_perp);
    const double disc = std::max(0.0, B * B - (dd - da * da) * c.C);
    return mix(cover, shade(std::min(1.0, std::sqrt(disc / dd) / c.radius)));
  }
  for (const SphereInView &s : spheres_) {
    if (surface != s.id) continue;
    if (!s.has_contour) return false;
    // The contour F(u, v) = (d.c)^2 - |d|^2 C = 0 near the pixel: two Newton
    // steps from its centre, then the tangent line there.
    double u = j, v = i, gu = 0, gv = 0;
    for (int step = 0; step < 3; ++step) {
      const double x = (u - u0) / px, y = (v - v0) / py, b = rayDot(x, y, s.c);
      const double F = b * b - (x * x + y * y + 1) * s.C;
      gu = 2 * (b * s.c[0] - s.C * x) / px, gv = 2 * (b * s.c[1] - s.C * y) / py;
      const double g2 = gu * gu + gv * gv;
      if (g2 <= 0) return false;
      if (step == 2) break;
      u -= F * gu / g2, v -= F * gv / g2;
    }
    if (std::hypot(u - j, v - i) > 2.0) return false;
    const HalfPlane tangent{gu, gv, -(gu * u + gv * v)};
    const PixelCover cover = coverPixel(j, i, &tangent, 1);
    const double x = (cover.u - u0) / px, y = (cover.v - v0) / py, dd = x * x + y * y + 1, b = rayDot(x, y, s.c);
    const double disc = std::max(0.0, b * b - dd * s.C);
    return mix(cover, shade(std::min(1.0, std::sqrt(disc / dd) / s.radius)));
  }
  for (const SquareInView &q : squares_) {
    if (surface != q.id) continue;
    if (!q.has_outline) return false;
    return mix(coverPixel(j, i, q.edges.data(), 4), kSquareGrey);
  }
  for (const HalfPlaneInView &h : half_planes_) {
    if (surface != h.id) continue;
    if (!h.has_outline) return false;
    return mix(coverPixel(j, i, h.edges.data(), 2), kSquareGrey);
  }
  return false;
}

/// The box filter by supersampling: the mean over the subsamples of the pixel square.
float Renderer::supersample(int i, int j) const {
  const std::size_t P = primitivesInView();
  const Span *spans = &spans_[std::size_t(i) * P];
  const double bg = backgroundAt(std::size_t(i) * width_ + j);
  double sum = 0;
  for (const auto &o : subpixel_offsets_) {
    const Sample s = castPixel(j + o[0], i + o[1], spans, j);
    sum += s.id < 0 ? bg : s.grey;
  }
  return float(sum / subpixel_offsets_.size());
}

}  // namespace primservo
