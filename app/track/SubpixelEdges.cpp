#include "SubpixelEdges.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <visp3/core/vpPixelMeterConversion.h>

#include "EdgeProfile.h"
#include "visp_ext/LineConvention.h"

namespace primservo {
namespace {

double bilinear(const vpImage<unsigned char> &I, double u, double v, BeyondBorder beyond) {
  if (beyond == BeyondBorder::replicate) {
    u = std::clamp(u, 0.0, I.getWidth() - 1.001);
    v = std::clamp(v, 0.0, I.getHeight() - 1.001);
  }
  const int j = static_cast<int>(std::floor(u)), i = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= static_cast<int>(I.getHeight()) || j + 1 >= static_cast<int>(I.getWidth()))
    return NAN;
  const double a = u - j, b = v - i;
  return (1 - a) * (1 - b) * I[i][j] + a * (1 - b) * I[i][j + 1] + (1 - a) * b * I[i + 1][j] + a * b * I[i + 1][j + 1];
}

/// bilinear() for a point known to have its four pixels in the image (u, v ≥ 0).
inline double bilinearInside(const vpImage<unsigned char> &I, double u, double v) {
  const int j = static_cast<int>(u), i = static_cast<int>(v);
  const double a = u - j, b = v - i;
  const unsigned char *row = I[i], *next = I[i + 1];
  return (1 - a) * (1 - b) * row[j] + a * (1 - b) * row[j + 1] + (1 - a) * b * next[j] + a * b * next[j + 1];
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

bool readNormalProfile(const vpImage<unsigned char> &I, const vpImagePoint &centre, double nu, double nv, int M,
                       int half, BeyondBorder beyond, double *samples) {
  const double u0 = centre.get_u(), v0 = centre.get_v();
  // The samples lie on a segment: when both of its ends are inside, all are,
  // and no sample needs its own bounds check (the common case, and the cost).
  // The bound is bilinear()'s replicate clamp: inside it, both modes agree.
  const double reach_u = half * std::fabs(nu), reach_v = half * std::fabs(nv);
  const bool inside = u0 - reach_u >= 0 && v0 - reach_v >= 0 && u0 + reach_u < I.getWidth() - 1.001 &&
                      v0 + reach_v < I.getHeight() - 1.001;
  for (int k = M - half; k <= M + half; ++k) {
    const double u = u0 + (k - M) * nu, v = v0 + (k - M) * nv;
    samples[k] = inside ? bilinearInside(I, u, v) : bilinear(I, u, v, beyond);
    if (std::isnan(samples[k])) return false;
  }
  return true;
}

std::optional<vpImagePoint> refineEdgePoint(const vpImage<unsigned char> &I, const vpImagePoint &site, double nu,
                                            double nv, int reach, BeyondBorder beyond, BlurredLevels levels) {
  // Intensity samples at t = −M … M along the normal, M leaving room for the
  // level fits of the widest ramp; a sharp edge reads only ±core of them.
  const int M = profileHalfLength(reach), n = 2 * M + 1;
  const int core = profileCoreLength(reach);
  double samples[96];
  if (n > 96) return std::nullopt;
  auto read = [&](int half) { return readNormalProfile(I, site, nu, nv, M, half, beyond, samples); };
  if (!read(core)) return std::nullopt;
  const auto edge = edgeInProfile(samples, reach, beyond == BeyondBorder::refuse && levels == BlurredLevels::beyond_half_ramp,
                                  [&] { return read(M); });
  if (!edge) return std::nullopt;
  const double t = *edge;
  vpImagePoint refined;
  refined.set_uv(site.get_u() + t * nu, site.get_v() + t * nv);
  return refined;
}

std::optional<ImageLine> fitLine(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                 const ImageLine &reference) {
  // An end site judged against the others' fit is dropped only farther than this (and 3 robust sigmas).
  constexpr double kLeaveOneOutFloorPx = 1.0;
  // ... and only on a line of this many kept sites (on fewer, the others do not fix a line to judge it by).
  constexpr size_t kLeaveOneOutSites = 10;
  std::vector<std::array<double, 2>> xy;
  xy.reserve(points.size());
  for (const auto &p : points) {
    double x = 0, y = 0;
    vpPixelMeterConversion::convertPoint(cam, p, x, y);
    xy.push_back({x, y});
  }
  std::vector<bool> keep(xy.size(), true);
  ImageLine line = reference;
  const double floor = 0.5 / cam.get_px();  // no site within half a pixel of the fit is dropped
  // Total least squares on the kept points; false with fewer than 3.
  auto fit = [&](const std::vector<bool> &use, ImageLine &out) {
    double mx = 0, my = 0, count = 0;
    for (size_t k = 0; k < xy.size(); ++k)
      if (use[k]) mx += xy[k][0], my += xy[k][1], ++count;
    if (count < 3) return false;
    mx /= count;
    my /= count;
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t k = 0; k < xy.size(); ++k) {
      if (!use[k]) continue;
      const double dx = xy[k][0] - mx, dy = xy[k][1] - my;
      sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
    }
    // The normal is the eigenvector of the scatter matrix with the smaller eigenvalue.
    const double direction = 0.5 * std::atan2(2 * sxy, sxx - syy);  // of the line
    out.theta = direction + M_PI / 2;
    out.rho = mx * std::cos(out.theta) + my * std::sin(out.theta);
    return true;
  };
  auto residual = [&](const ImageLine &l, size_t k) {
    return std::fabs(xy[k][0] * std::cos(l.theta) + xy[k][1] * std::sin(l.theta) - l.rho);
  };
  // 3 robust sigmas of the kept points' residuals, at least `least`.
  auto limitOf = [&](const ImageLine &l, const std::vector<bool> &use, double least) {
    std::vector<double> kept;
    for (size_t k = 0; k < xy.size(); ++k)
      if (use[k]) kept.push_back(residual(l, k));
    return std::max(3 * 1.4826 * median(kept), least);
  };
  // Fit, drop what lies far off the fit, fit again: until the kept set stays
  // (a few passes: sites on texture beyond the end of an edge tilt the first fit).
  for (int pass = 0; pass < 5; ++pass) {
    if (!fit(keep, line)) return std::nullopt;
    const double limit = limitOf(line, keep, floor);
    bool changed = false;
    for (size_t k = 0; k < xy.size(); ++k) {
      const bool k_keep = residual(line, k) <= limit;
      changed = changed || k_keep != keep[k];
      keep[k] = k_keep;
    }
    if (!changed) break;
  }
  if (!fit(keep, line)) return std::nullopt;
  // An end site on something else (a corner, texture beyond the edge's end)
  // tilts the fit towards itself and hides in the scatter it makes: one edge
  // point 3 px off at an end of 14 on a square's side turned the fit 1°, the
  // others' residuals grew, and 3 robust sigmas kept it. The end site farther
  // off the fit is judged against the fit of the others, again while one is
  // dropped, at most a quarter of them.
  const size_t kept_count = static_cast<size_t>(std::count(keep.begin(), keep.end(), true));
  for (size_t dropped = 0; 4 * (dropped + 1) <= kept_count && kept_count >= kLeaveOneOutSites; ++dropped) {
    // The kept sites first and last along the line.
    const double along_u = -std::sin(line.theta), along_v = std::cos(line.theta);
    size_t first = xy.size(), last = xy.size();
    for (size_t k = 0; k < xy.size(); ++k) {
      if (!keep[k]) continue;
      const double t = xy[k][0] * along_u + xy[k][1] * along_v;
      if (first == xy.size() || t < xy[first][0] * along_u + xy[first][1] * along_v) first = k;
      if (last == xy.size() || t > xy[last][0] * along_u + xy[last][1] * along_v) last = k;
    }
    const size_t worst = residual(line, first) >= residual(line, last) ? first : last;
    std::vector<bool> others = keep;
    others[worst] = false;
    ImageLine without;
    if (!fit(others, without) || residual(without, worst) <= limitOf(without, others, kLeaveOneOutFloorPx / cam.get_px()))
      break;
    keep = std::move(others);
    line = without;
  }
  // A stretch at an end beyond a gap along the line (the sites between found
  // no edge: the edge ended there) that lies off the others' fit is on
  // something else, however few its points and whichever way they lean: two
  // edge points 15 px past a square's corner, on the background's edge, hid
  // each other from the end site's test above and turned the fit 2-4° (mire-2
  // at half size). Judged at each end, up to a quarter of the points, on a
  // line of kDetachedOthers others at least.
  constexpr size_t kDetachedOthers = 6;
  constexpr double kDetachedGapSpacings = 2.5;  // a gap this many times the median spacing along the line
  constexpr double kDetachedFloorPx = 1.5;      // and the stretch this far off the others' fit at least
  for (int end = 0; end < 2; ++end) {
    const double along_u = -std::sin(line.theta), along_v = std::cos(line.theta);
    std::vector<std::pair<double, size_t>> order;  // abscissa along the line, point
    for (size_t k = 0; k < xy.size(); ++k)
      if (keep[k]) order.emplace_back(xy[k][0] * along_u + xy[k][1] * along_v, k);
    if (order.size() < kDetachedOthers + 1) break;
    std::sort(order.begin(), order.end());
    if (end == 1) std::reverse(order.begin(), order.end());
    std::vector<double> spacings;
    for (size_t i = 1; i < order.size(); ++i) spacings.push_back(std::fabs(order[i].first - order[i - 1].first));
    const double spacing = median(spacings);
    // The widest gap within the end's quarter.
    size_t group = 0;
    double widest = 0;
    for (size_t g = 1; 4 * g <= order.size() && order.size() - g >= kDetachedOthers; ++g)
      if (spacings[g - 1] > widest) widest = spacings[g - 1], group = g;
    if (group == 0 || !(widest > kDetachedGapSpacings * spacing)) continue;
    std::vector<bool> others = keep;
    for (size_t i = 0; i < group; ++i) others[order[i].second] = false;
    ImageLine without;
    if (!fit(others, without)) continue;
    std::vector<double> off;
    for (size_t i = 0; i < group; ++i) off.push_back(residual(without, order[i].second));
    if (median(off) <= limitOf(without, others, kDetachedFloorPx / cam.get_px())) continue;
    keep = std::move(others);
    line = without;
  }
  alignLineToReference(line.rho, line.theta, reference.rho, reference.theta);
  return line;
}

namespace {

/// Direct ellipse fit (OpenCV) in pixels; returns centre and Σ (pixels²).
struct PixelEllipse {
  double uc, vc, n20, n11, n02;
};

/// The mean of the points (u, v).
std::pair<double, double> centroid(const std::vector<vpImagePoint> &points) {
  double mu = 0, mv = 0;
  for (const auto &p : points) mu += p.get_u(), mv += p.get_v();
  return {mu / points.size(), mv / points.size()};
}

std::optional<PixelEllipse> fitPixelEllipse(const std::vector<vpImagePoint> &points) {
  if (points.size() < 6) return std::nullopt;
  // OpenCV fits in float: centre the points first so no precision is lost.
  const auto [mu, mv] = centroid(points);
  std::vector<cv::Point2f> uv;
  for (const auto &p : points) uv.emplace_back(static_cast<float>(p.get_u() - mu), static_cast<float>(p.get_v() - mv));
  cv::RotatedRect fit;
  try {
    // Not fitEllipseDirect: in Debian's OpenCV 4.6 it departs from the other
    // fits on a short arc (0.6 px of centre on ellipse-1's frame 39, where
    // fitEllipse and fitEllipseAMS agree with each other and with OpenCV 5.1's
    // three fits to 0.03 px).
    fit = cv::fitEllipse(uv);
  } catch (const cv::Exception &) {
    return std::nullopt;
  }
  const double a = fit.size.width / 2, b = fit.size.height / 2;
  if (!(a > 0 && b > 0) || !std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
  const double phi = fit.angle * M_PI / 180.0, c = std::cos(phi), s = std::sin(phi);
  // Moments of the filled ellipse: Σ = R diag(a², b²) Rᵀ / 4.
  return PixelEllipse{mu + fit.center.x, mv + fit.center.y, (a * a * c * c + b * b * s * s) / 4,
                      (a * a - b * b) * s * c / 4, (a * a * s * s + b * b * c * c) / 4};
}

/// The same fit as cv::fitEllipse above (the algebraic least-squares ellipse), in two steps:
/// the conic a x² + b xy + c y² + d x + e y = 1 gives the centre (where its
/// gradient vanishes); the centred conic q0 X² + q1 XY + q2 Y² = 1 then gives
/// the axes, Σ = Q⁻¹ / 4 with Q = [q0, q1/2; q1/2, q2]. Solved from its
/// normal equations (5×5, then 3×3) in double instead of OpenCV's SVD of the
/// N×5 system: the sphere's tracking went from 1.22× to 1.04× bare
/// vpMeEllipse (`make bench`), and no float rounding.
std::optional<PixelEllipse> normalEquationsEllipse(const std::vector<vpImagePoint> &points) {
  if (points.size() < 6) return std::nullopt;
  // Centred on the mean and scaled to unit spread: the equations stay well conditioned.
  const auto [mu, mv] = centroid(points);
  double spread = 0;
  for (const auto &p : points) spread += (p.get_u() - mu) * (p.get_u() - mu) + (p.get_v() - mv) * (p.get_v() - mv);
  const double scale = std::sqrt(spread / points.size());
  if (!(scale > 0)) return fitPixelEllipse(points);
  cv::Matx<double, 5, 5> normal = cv::Matx<double, 5, 5>::zeros();
  cv::Vec<double, 5> rhs = cv::Vec<double, 5>::all(0);
  for (const auto &p : points) {
    const double x = (p.get_u() - mu) / scale, y = (p.get_v() - mv) / scale;
    const double row[5] = {x * x, x * y, y * y, x, y};
    for (int r = 0; r < 5; ++r) {
      rhs[r] += row[r];
      for (int c = r; c < 5; ++c) normal(r, c) += row[r] * row[c];
    }
  }
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < r; ++c) normal(r, c) = normal(c, r);
  const cv::Vec<double, 5> k = normal.solve(rhs, cv::DECOMP_CHOLESKY);
  // Centre: 2a x0 + b y0 = −d, b x0 + 2c y0 = −e.
  const double det = 4 * k[0] * k[2] - k[1] * k[1];
  if (!(det > 0) || !std::isfinite(det)) return fitPixelEllipse(points);  // not an ellipse
  const double x0 = (-2 * k[2] * k[3] + k[1] * k[4]) / det, y0 = (k[1] * k[3] - 2 * k[0] * k[4]) / det;
  cv::Matx33d centred = cv::Matx33d::zeros();
  cv::Vec3d centred_rhs(0, 0, 0);
  for (const auto &p : points) {
    const double X = (p.get_u() - mu) / scale - x0, Y = (p.get_v() - mv) / scale - y0;
    const double row[3] = {X * X, X * Y, Y * Y};
    for (int r = 0; r < 3; ++r) {
      centred_rhs[r] += row[r];
      for (int c = 0; c < 3; ++c) centred(r, c) += row[r] * row[c];
    }
  }
  const cv::Vec3d q = centred.solve(centred_rhs, cv::DECOMP_CHOLESKY);
  const double q11 = q[1] / 2, det_q = q[0] * q[2] - q11 * q11;
  if (!(q[0] > 0 && det_q > 0) || !std::isfinite(det_q)) return fitPixelEllipse(points);
  // Σ = Q⁻¹ / 4, in pixels (× scale²).
  const double f = scale * scale / (4 * det_q);
  return PixelEllipse{mu + scale * x0, mv + scale * y0, f * q[2], -f * q11, f * q[0]};
}

/// Approximate distance (pixels) of p to the ellipse boundary (p − c)ᵀ Σ⁻¹ (p − c) = 4.
double distanceToEllipse(const PixelEllipse &e, const vpImagePoint &p) {
  const double det = e.n20 * e.n02 - e.n11 * e.n11;
  const double du = p.get_u() - e.uc, dv = p.get_v() - e.vc;
  const double q = (e.n02 * du * du - 2 * e.n11 * du * dv + e.n20 * dv * dv) / det;
  const double radius = std::hypot(du, dv);
  return std::fabs(std::sqrt(q) / 2 - 1) * radius;
}

}  // namespace

std::optional<ImageEllipse> fitEllipse(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                       EllipseSolver solver) {
  const auto solve = [solver](const std::vector<vpImagePoint> &p) {
    return solver == EllipseSolver::normal_equations ? normalEquationsEllipse(p) : fitPixelEllipse(p);
  };
  auto fit = solve(points);
  if (!fit) return std::nullopt;
  // One pass of outlier rejection: sites that latched onto another edge.
  std::vector<double> distances;
  for (const auto &p : points) distances.push_back(distanceToEllipse(*fit, p));
  const double limit = std::max(3 * 1.4826 * median(distances), 0.5);
  std::vector<vpImagePoint> inliers;
  for (size_t k = 0; k < points.size(); ++k)
    if (distances[k] <= limit) inliers.push_back(points[k]);
  if (inliers.size() < points.size()) {
    if (auto refit = solve(inliers)) fit = refit;
  }
  const double px = cam.get_px(), py = cam.get_py();
  ImageEllipse e;
  e.xc = (fit->uc - cam.get_u0()) / px;
  e.yc = (fit->vc - cam.get_v0()) / py;
  e.n20 = fit->n20 / (px * px);
  e.n11 = fit->n11 / (px * py);
  e.n02 = fit->n02 / (py * py);
  return e;
}

}  // namespace primservo
