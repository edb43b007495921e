// Tests of the scene renderer: silhouettes where the geometry puts them (to a
// tenth of a pixel), occlusion, blur, noise, determinism, background.
//
// The expected silhouettes come from the geometry, not from the renderer:
// cylinder limbs from ViSP's vpCylinder, the sphere's contour from the cone of
// rays tangent to it (cross-checked against vpSphere), square edges from the
// projected corners.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <numeric>
#include <optional>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpSphere.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeLine.h>

#include "Renderer.h"

namespace primservo {
namespace {

constexpr unsigned kWidth = 640, kHeight = 480;
constexpr double kBackground = 60.0;

vpCameraParameters testCamera() { return vpCameraParameters(800, 800, 320, 240); }

/// cMo from a translation (m) and a θu rotation (degrees).
vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg) {
  return vpHomogeneousMatrix(tx, ty, tz, vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg));
}

vpImage<unsigned char> renderOnce(const std::vector<Primitive> &scene, const vpHomogeneousMatrix &cMo,
                                  const RenderSettings &settings = {}) {
  Renderer renderer(scene, testCamera(), kWidth, kHeight, settings);
  vpImage<unsigned char> I;
  renderer.render(cMo, I);
  return I;
}

CylinderPrimitive testCylinder() {
  CylinderPrimitive cylinder;
  cylinder.axis = {0, 1, 0};
  cylinder.point = {0, 0, 0};
  cylinder.radius = 0.04;
  cylinder.length = 0.8;
  return cylinder;
}

/// vpImage::operator== is not const in ViSP 3.5.
bool sameImage(const vpImage<unsigned char> &a, const vpImage<unsigned char> &b) {
  return a.getWidth() == b.getWidth() && a.getHeight() == b.getHeight() &&
         std::equal(a.bitmap, a.bitmap + a.getSize(), b.bitmap);
}

std::vector<double> row(const vpImage<unsigned char> &I, unsigned i) {
  std::vector<double> values(I.getWidth());
  for (unsigned j = 0; j < I.getWidth(); ++j) values[j] = I[i][j];
  return values;
}

std::vector<double> column(const vpImage<unsigned char> &I, unsigned j) {
  std::vector<double> values(I.getHeight());
  for (unsigned i = 0; i < I.getHeight(); ++i) values[i] = I[i][j];
  return values;
}

/// Grey level of the object at position k of a profile, extrapolated by a
/// least-squares line through the four pixels from `from` on, in direction dir.
double extrapolatedObject(const std::vector<double> &profile, int from, int dir, double k) {
  double s = 0, st = 0, stt = 0, sv = 0, stv = 0;
  for (int m = 0; m < 4; ++m) {
    const double t = m, value = profile[from + m * dir];
    s += 1, st += t, stt += t * t, sv += value, stv += t * value;
  }
  const double slope = (s * stv - st * sv) / (s * stt - st * st);
  const double intercept = (sv - slope * st) / s;
  return intercept + slope * (k - from) * dir;
}

/// Sub-pixel position of a silhouette along a profile (a row or a column),
/// scanning from `start` (on the background) in direction `dir` (+1 / -1).
///
/// For a box-filtered image the grey level of a pixel is bg + coverage (O - bg),
/// O the object's grey level, and the covered length of a window of pixels is
/// the sum of their coverages; the edge lies that far before the window's end.
/// O is extrapolated from pixels further inside (shading varies slowly near
/// the silhouette). Exact for a straight edge of constant O.
std::optional<double> coverageEdge(const std::vector<double> &profile, int start, int dir, double bg) {
  const int n = int(profile.size());
  int k0 = start;
  while (k0 >= 0 && k0 < n && profile[k0] - bg <= 10) k0 += dir;
  const int first = k0 - 2 * dir, last = k0 + 2 * dir, inner = k0 + 3 * dir;
  auto inside = [n](int k) { return k >= 0 && k < n; };
  if (!inside(first) || !inside(inner + 3 * dir)) return std::nullopt;
  double covered = 0;
  for (int k = first; k != last + dir; k += dir) {
    const double object = extrapolatedObject(profile, inner, dir, k);
    covered += std::clamp((profile[k] - bg) / (object - bg), 0.0, 1.0);
  }
  return last + 0.5 * dir - covered * dir;
}

/// Where the profile crosses the mid-level between bg and the object's grey
/// level at the edge, by linear interpolation between pixel centres. The
/// object's level is extrapolated from the pixels `inner` and further past the
/// first pixel above bg + 10.
std::optional<double> midLevelCrossing(const std::vector<double> &profile, int start, int dir, double bg,
                                       int inner) {
  const int n = int(profile.size());
  int k0 = start;
  while (k0 >= 0 && k0 < n && profile[k0] - bg <= 10) k0 += dir;
  const int from = k0 + inner * dir;
  if (k0 - 2 * dir < 0 || k0 - 2 * dir >= n || from + 3 * dir < 0 || from + 3 * dir >= n) return std::nullopt;
  double crossing = k0;
  for (int iteration = 0; iteration < 3; ++iteration) {  // the level depends on where the edge is
    const double level = 0.5 * (bg + extrapolatedObject(profile, from, dir, crossing));
    int k = k0 - 2 * dir;
    while (profile[k + dir] < level) k += dir;
    crossing = k + dir * (level - profile[k]) / (profile[k + dir] - profile[k]);
  }
  return crossing;
}

/// u of the line x cos θ + y sin θ = ρ (normalised coordinates) at image row v.
double lineUAtRow(double rho, double theta, double v, const vpCameraParameters &cam) {
  const double y = (v - cam.get_v0()) / cam.get_py();
  return cam.get_u0() + cam.get_px() * (rho - y * std::sin(theta)) / std::cos(theta);
}

/// Expected left and right limbs (u) of a cylinder at row v, from vpCylinder.
std::pair<double, double> cylinderLimbsAtRow(const CylinderPrimitive &c, const vpHomogeneousMatrix &cMo,
                                             double v) {
  vpCylinder cyl(c.axis[0], c.axis[1], c.axis[2], c.point[0], c.point[1], c.point[2], c.radius);
  cyl.track(cMo);
  const vpCameraParameters cam = testCamera();
  const double u1 = lineUAtRow(cyl.getRho1(), cyl.getTheta1(), v, cam);
  const double u2 = lineUAtRow(cyl.getRho2(), cyl.getTheta2(), v, cam);
  return {std::min(u1, u2), std::max(u1, u2)};
}

struct LineFit {
  double a = 0, b = 0;  // u = a + b v
};

LineFit fitLine(const std::vector<double> &v, const std::vector<double> &u) {
  const double n = double(v.size());
  const double mv = std::accumulate(v.begin(), v.end(), 0.0) / n;
  const double mu = std::accumulate(u.begin(), u.end(), 0.0) / n;
  double svv = 0, svu = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    svv += (v[k] - mv) * (v[k] - mv);
    svu += (v[k] - mv) * (u[k] - mu);
  }
  LineFit fit;
  fit.b = svu / svv;
  fit.a = mu - fit.b * mv;
  return fit;
}

struct EdgeErrors {
  double max_row = 0;   ///< largest per-row error, px
  double max_fit = 0;   ///< largest error of the fitted line over the rows, px
  int rows = 0;
};

/// Measures one cylinder limb per row and compares it with the expected one.
EdgeErrors compareLimb(const vpImage<unsigned char> &I, const CylinderPrimitive &c,
                       const vpHomogeneousMatrix &cMo, bool left, int vmin, int vmax,
                       const std::function<std::optional<double>(const std::vector<double> &, int, int)> &edge) {
  std::vector<double> vs, measured, expected;
  for (int v = vmin; v <= vmax; ++v) {
    const auto [uL, uR] = cylinderLimbsAtRow(c, cMo, v);
    const double u_expected = left ? uL : uR;
    const int start = int(std::lround(u_expected)) + (left ? -8 : 8);
    const auto u = edge(row(I, v), start, left ? 1 : -1);
    if (!u) continue;
    vs.push_back(v), measured.push_back(*u), expected.push_back(u_expected);
  }
  EdgeErrors errors;
  errors.rows = int(vs.size());
  if (vs.size() < 2) return errors;
  const LineFit fit = fitLine(vs, measured);
  for (std::size_t k = 0; k < vs.size(); ++k) {
    errors.max_row = std::max(errors.max_row, std::fabs(measured[k] - expected[k]));
    errors.max_fit = std::max(errors.max_fit, std::fabs(fit.a + fit.b * vs[k] - expected[k]));
  }
  return errors;
}

auto coverage = [](const std::vector<double> &p, int start, int dir) {
  return coverageEdge(p, start, dir, kBackground);
};
auto midLevel = [](const std::vector<double> &p, int start, int dir) {
  return midLevelCrossing(p, start, dir, kBackground, 3);
};

class CylinderSilhouette : public ::testing::TestWithParam<vpHomogeneousMatrix> {};

TEST_P(CylinderSilhouette, LimbsMatchVpCylinderToATenthOfAPixel) {
  const CylinderPrimitive cylinder = testCylinder();
  const vpHomogeneousMatrix cMo = GetParam();
  const vpImage<unsigned char> I = renderOnce({cylinder}, cMo);
  for (bool left : {true, false}) {
    const EdgeErrors cov = compareLimb(I, cylinder, cMo, left, 60, 420, coverage);
    const EdgeErrors mid = compareLimb(I, cylinder, cMo, left, 60, 420, midLevel);
    SCOPED_TRACE(left ? "left limb" : "right limb");
    EXPECT_GT(cov.rows, 300);
    EXPECT_LT(cov.max_row, 0.1);
    EXPECT_LT(cov.max_fit, 0.05);
    // Linear interpolation of the mid-level crossing is itself biased by up to
    // 0.086 px when every row has the same sub-pixel phase (vertical limbs);
    // the coverage estimator above has no such bias, hence its tighter bound.
    EXPECT_GT(mid.rows, 300);
    EXPECT_LT(mid.max_fit, 0.1);
    std::cout << (left ? "left " : "right") << " limb: coverage max row error " << cov.max_row
              << " px, fitted line " << cov.max_fit << " px; mid-level max row error " << mid.max_row
              << " px, fitted line " << mid.max_fit << " px\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Poses, CylinderSilhouette,
                         ::testing::Values(pose(0, 0, 1, 0, 0, 0),             // vertical, centred
                                           pose(0.0123, 0, 1, 0, 0, 0),         // vertical, sub-pixel offset
                                           pose(0.05, -0.02, 1.0, 10, 5, 20),   // tilted
                                           pose(-0.08, 0.03, 0.9, -15, 25, -35)));

// What the silhouettes are for: ViSP's moving-edge line tracker, with the
// task file's default settings, on a noisy frame, locks onto the true limbs.
// Its own accuracy bounds the tolerance: in ViSP 3.5 the sites sit on whole
// pixels along the normal and stay put unless the likelihood improves, so the
// fitted line lands 0.3-0.75 px from the limb depending on where it started
// (the renderer's own edges are checked to 0.1 px above).
TEST(Renderer, MovingEdgeTrackerFindsTheTrueLimbs) {
  const CylinderPrimitive cylinder = testCylinder();
  const vpHomogeneousMatrix cMo = pose(0.05, -0.02, 1.0, 10, 5, 20);
  RenderSettings settings;
  settings.noise_sigma = 2.0;
  vpImage<unsigned char> I = renderOnce({cylinder}, cMo, settings);
  vpMe me;
  me.setRange(10);
  me.setThreshold(15000);
  me.setSampleStep(5);
  me.setMaskSize(5);
  for (bool left : {true, false}) {
    vpMeLine line;
    line.setMe(&me);
    line.setDisplay(vpMeSite::NONE);
    auto limbPoint = [&](double v) {
      const auto [uL, uR] = cylinderLimbsAtRow(cylinder, cMo, v);
      return vpImagePoint(v, (left ? uL : uR) + 1.5);  // start 1.5 px off the limb
    };
    line.initTracking(I, limbPoint(100), limbPoint(380));
    for (int k = 0; k < 3; ++k) line.track(I);
    double A, B, C;  // A i + B j + C = 0
    line.getEquationParam(A, B, C);
    double max_distance = 0;
    for (double v = 100; v <= 380; v += 20) {
      const auto [uL, uR] = cylinderLimbsAtRow(cylinder, cMo, v);
      const double signed_distance = (A * v + B * (left ? uL : uR) + C) / std::hypot(A, B) * (B > 0 ? 1 : -1);
      max_distance = std::max(max_distance, std::fabs(signed_distance));
    }
    std::cout << (left ? "left " : "right") << " limb tracked by vpMeLine: max distance " << max_distance
              << " px\n";
    EXPECT_LT(max_distance, 1.0);
  }
}

TEST(Renderer, CylinderIsBrighterThanBackgroundEverywhereAndWithinItsShadingRange) {
  const vpImage<unsigned char> I = renderOnce({testCylinder()}, pose(0.05, -0.02, 1.0, 10, 5, 20));
  const CylinderPrimitive c = testCylinder();
  for (int v = 60; v <= 420; v += 10) {
    const auto [uL, uR] = cylinderLimbsAtRow(c, pose(0.05, -0.02, 1.0, 10, 5, 20), v);
    for (int u = int(std::ceil(uL + 1)); u <= int(std::floor(uR - 1)); ++u) {
      EXPECT_GE(I[v][u], 130) << "at (" << u << ", " << v << ")";
      EXPECT_LE(I[v][u], 230) << "at (" << u << ", " << v << ")";
    }
    EXPECT_EQ(I[v][int(uL) - 3], kBackground);
    EXPECT_EQ(I[v][int(uR) + 4], kBackground);
  }
}

/// The sphere's contour from the cone of rays tangent to it: a ray d = (x, y, 1)
/// touches the sphere (centre C, radius R, camera frame) when
/// (d.C)^2 = |d|^2 (|C|^2 - R^2). Returns the crossings (normalised) of the line
/// y = const (or x = const when `along_column`) with that conic, sorted.
std::optional<std::pair<double, double>> sphereContourCrossings(const Vec3 &C, double R, double fixed,
                                                                bool along_column) {
  const double S = C[0] * C[0] + C[1] * C[1] + C[2] * C[2] - R * R;
  // Unknown w (x on a row, y on a column); fixed coordinate f: (w Cw + f Cf + Cz)^2 = (w^2 + f^2 + 1) S.
  const double Cw = along_column ? C[1] : C[0], Cf = along_column ? C[0] : C[1];
  const double k = fixed * Cf + C[2];
  const double a = Cw * Cw - S, b = 2 * Cw * k, c = k * k - (fixed * fixed + 1) * S;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double w1 = (-b - std::sqrt(disc)) / (2 * a), w2 = (-b + std::sqrt(disc)) / (2 * a);
  return std::make_pair(std::min(w1, w2), std::max(w1, w2));
}

using Vec2 = std::array<double, 2>;

/// Gradient of the tangent-cone conic at normalised (x, y): the contour's normal.
Vec2 sphereContourNormal(const Vec3 &C, double R, double x, double y) {
  const double S = C[0] * C[0] + C[1] * C[1] + C[2] * C[2] - R * R;
  const double k = x * C[0] + y * C[1] + C[2];
  return {2 * C[0] * k - 2 * x * S, 2 * C[1] * k - 2 * y * S};
}

Vec3 toCamera(const vpHomogeneousMatrix &cMo, const Vec3 &oP) {
  Vec3 cP;
  for (unsigned r = 0; r < 3; ++r) cP[r] = cMo[r][0] * oP[0] + cMo[r][1] * oP[1] + cMo[r][2] * oP[2] + cMo[r][3];
  return cP;
}

TEST(Renderer, ConeContourOfSphereAgreesWithVpSphere) {
  SpherePrimitive sphere;
  sphere.center = {0.03, -0.02, 0.0};
  sphere.radius = 0.05;
  const vpHomogeneousMatrix cMo = pose(0.04, 0.03, 0.6, 5, -8, 3);
  vpSphere vp_sphere(sphere.center[0], sphere.center[1], sphere.center[2], sphere.radius);
  vp_sphere.track(cMo);
  // vpSphere's ellipse: (p - c)^T N^-1 (p - c) = 4, N = [[n20, n11], [n11, n02]].
  const double n20 = vp_sphere.get_n20(), n11 = vp_sphere.get_n11(), n02 = vp_sphere.get_n02();
  const double det = n20 * n02 - n11 * n11;
  const Vec3 C = toCamera(cMo, sphere.center);
  const double cam_px = testCamera().get_px();
  for (double y = vp_sphere.get_y() - 0.05; y <= vp_sphere.get_y() + 0.05; y += 0.01) {
    const auto crossings = sphereContourCrossings(C, sphere.radius, y, false);
    ASSERT_TRUE(crossings);
    for (double x : {crossings->first, crossings->second}) {
      const double dx = x - vp_sphere.get_x(), dy = y - vp_sphere.get_y();
      const double q = (n02 * dx * dx - 2 * n11 * dx * dy + n20 * dy * dy) / det;
      // q = 4 on the contour; convert the mismatch to pixels along the radius.
      const double radius_px = cam_px * std::hypot(dx, dy);
      EXPECT_NEAR(radius_px * (std::sqrt(q / 4) - 1), 0.0, 0.01) << "at y = " << y;
    }
  }
}

TEST(Renderer, SphereContourMatchesGeometryToATenthOfAPixel) {
  SpherePrimitive sphere;
  sphere.center = {0.03, -0.02, 0.0};
  sphere.radius = 0.05;
  const vpHomogeneousMatrix cMo = pose(0.04, 0.03, 0.6, 5, -8, 3);
  const vpImage<unsigned char> I = renderOnce({sphere}, cMo);
  const vpCameraParameters cam = testCamera();
  const Vec3 C = toCamera(cMo, sphere.center);
  double max_error = 0;
  int measured = 0;
  // Rows measure the left and right parts of the contour, columns the top and
  // bottom: keep the crossings where the contour's normal is within 45 degrees
  // of the scan direction.
  for (bool along_column : {false, true}) {
    const int n = along_column ? int(kWidth) : int(kHeight);
    for (int f = 0; f < n; ++f) {
      const double fixed = along_column ? (f - cam.get_u0()) / cam.get_px() : (f - cam.get_v0()) / cam.get_py();
      const auto crossings = sphereContourCrossings(C, sphere.radius, fixed, along_column);
      if (!crossings) continue;
      const double scale = along_column ? cam.get_py() : cam.get_px();
      const double offset = along_column ? cam.get_v0() : cam.get_u0();
      const double w_lo = offset + scale * crossings->first, w_hi = offset + scale * crossings->second;
      const std::vector<double> profile = along_column ? column(I, f) : row(I, f);
      for (int dir : {1, -1}) {
        const double w = dir > 0 ? crossings->first : crossings->second;
        const Vec2 normal = along_column ? sphereContourNormal(C, sphere.radius, fixed, w)
                                         : sphereContourNormal(C, sphere.radius, w, fixed);
        const double along_scan = std::fabs(along_column ? normal[1] : normal[0]);
        if (along_scan < std::fabs(along_column ? normal[0] : normal[1])) continue;
        const double expected = dir > 0 ? w_lo : w_hi;
        const auto got = coverageEdge(profile, int(std::lround(expected)) - 8 * dir, dir, kBackground);
        ASSERT_TRUE(got);
        max_error = std::max(max_error, std::fabs(*got - expected));
        ++measured;
      }
    }
  }
  std::cout << "sphere contour: " << measured << " crossings, max error " << max_error << " px\n";
  EXPECT_GT(measured, 200);
  EXPECT_LT(max_error, 0.1);
}

TEST(Renderer, SquareEdgesMatchProjectedCornersToATenthOfAPixel) {
  SquarePrimitive square;
  square.center = {0.01, 0.0, 0.0};
  square.normal = {0, 0, 1};
  square.side = 0.2;
  const vpHomogeneousMatrix cMo = pose(0.02, 0.01, 1.0, 20, -15, 30);
  const vpImage<unsigned char> I = renderOnce({square}, cMo);
  const vpCameraParameters cam = testCamera();
  std::vector<std::array<double, 2>> corners;  // (u, v)
  for (const Vec3 &oP : squareCorners(square)) {
    const Vec3 cP = toCamera(cMo, oP);
    corners.push_back({cam.get_u0() + cam.get_px() * cP[0] / cP[2], cam.get_v0() + cam.get_py() * cP[1] / cP[2]});
  }
  double max_error = 0;
  int measured = 0;
  for (int v = 0; v < int(kHeight); ++v) {
    bool near_corner = false;
    for (const auto &c : corners) near_corner = near_corner || std::fabs(c[1] - v) < 8;
    if (near_corner) continue;
    std::vector<double> us;  // the row's crossings with the four projected edges
    for (int k = 0; k < 4; ++k) {
      const auto &p = corners[k], &q = corners[(k + 1) % 4];
      if ((p[1] - v) * (q[1] - v) >= 0) continue;
      us.push_back(p[0] + (q[0] - p[0]) * (v - p[1]) / (q[1] - p[1]));
    }
    if (us.size() != 2) continue;
    std::sort(us.begin(), us.end());
    const std::vector<double> profile = row(I, v);
    const auto left = coverageEdge(profile, int(std::lround(us[0])) - 8, 1, kBackground);
    const auto right = coverageEdge(profile, int(std::lround(us[1])) + 8, -1, kBackground);
    ASSERT_TRUE(left && right);
    max_error = std::max({max_error, std::fabs(*left - us[0]), std::fabs(*right - us[1])});
    measured += 2;
  }
  std::cout << "square edges: " << measured << " crossings, max error " << max_error << " px\n";
  EXPECT_GT(measured, 200);
  EXPECT_LT(max_error, 0.1);
  // Flat and uniform inside.
  const double uc = 0.25 * (corners[0][0] + corners[1][0] + corners[2][0] + corners[3][0]);
  const double vc = 0.25 * (corners[0][1] + corners[1][1] + corners[2][1] + corners[3][1]);
  EXPECT_EQ(I[int(vc)][int(uc)], Renderer::kSquareGrey);
}

TEST(Renderer, BlurKeepsTheLimbsWhereTheyAre) {
  const CylinderPrimitive cylinder = testCylinder();
  const vpHomogeneousMatrix cMo = pose(0.05, -0.02, 1.0, 10, 5, 20);
  RenderSettings settings;
  settings.blur_sigma = 1.0;
  const vpImage<unsigned char> I = renderOnce({cylinder}, cMo, settings);
  auto blurred_mid_level = [](const std::vector<double> &p, int start, int dir) {
    return midLevelCrossing(p, start, dir, kBackground, 6);  // outside the blur's reach
  };
  for (bool left : {true, false}) {
    const EdgeErrors mid = compareLimb(I, cylinder, cMo, left, 60, 420, blurred_mid_level);
    std::cout << (left ? "left " : "right") << " limb blurred: mid-level fitted line error " << mid.max_fit
              << " px, max row " << mid.max_row << " px\n";
    EXPECT_GT(mid.rows, 300);
    EXPECT_LT(mid.max_fit, 0.1);
  }
}

/// Grey levels inside the sphere's rendered disc (with a margin) and far from it.
TEST(Renderer, NearestPrimitiveHidesTheOthers) {
  const CylinderPrimitive cylinder = testCylinder();
  const vpHomogeneousMatrix cMo = pose(0, 0, 1, 0, 0, 0);
  for (double sphere_z : {-0.3, 0.3}) {  // in front of the cylinder, then behind it
    SpherePrimitive sphere;
    sphere.center = {0.03, 0.05, sphere_z};
    sphere.radius = 0.05;
    const vpImage<unsigned char> both = renderOnce({cylinder, sphere}, cMo);
    const vpImage<unsigned char> only_sphere = renderOnce({sphere}, cMo);
    const vpImage<unsigned char> only_cylinder = renderOnce({cylinder}, cMo);
    // A 5x5 neighbourhood that is all object (or all background) is away from
    // any silhouette, where the box filter and the pixel centre agree.
    auto allAround = [](const vpImage<unsigned char> &I, int i, int j, bool object) {
      for (int di = -2; di <= 2; ++di)
        for (int dj = -2; dj <= 2; ++dj) {
          const int value = I[i + di][j + dj];
          if (object ? value < Renderer::kAmbient - 1 : value != kBackground) return false;
        }
      return true;
    };
    const bool sphere_wins = sphere_z < 0;
    int overlap = 0;
    for (int i = 2; i < int(kHeight) - 2; ++i)
      for (int j = 2; j < int(kWidth) - 2; ++j) {
        const bool in_sphere = allAround(only_sphere, i, j, true);
        const bool in_cylinder = allAround(only_cylinder, i, j, true);
        const bool off_sphere = allAround(only_sphere, i, j, false);
        const bool off_cylinder = allAround(only_cylinder, i, j, false);
        if (in_sphere && in_cylinder) {
          ++overlap;
          ASSERT_EQ(both[i][j], sphere_wins ? only_sphere[i][j] : only_cylinder[i][j])
              << "at (" << j << ", " << i << "), sphere z = " << sphere_z;
        } else if (in_sphere && off_cylinder) {
          ASSERT_EQ(both[i][j], only_sphere[i][j]) << "at (" << j << ", " << i << ")";
        } else if (in_cylinder && off_sphere) {
          ASSERT_EQ(both[i][j], only_cylinder[i][j]) << "at (" << j << ", " << i << ")";
        }
      }
    EXPECT_GT(overlap, 1000);
  }
}

TEST(Renderer, SameSeedSameFramesOtherSeedOtherNoise) {
  const std::vector<Primitive> scene{testCylinder()};
  const vpHomogeneousMatrix cMo = pose(0.05, -0.02, 1.0, 10, 5, 20);
  RenderSettings settings;
  settings.noise_sigma = 3.0;
  settings.blur_sigma = 0.7;
  settings.seed = 7;
  Renderer a(scene, testCamera(), kWidth, kHeight, settings), b(scene, testCamera(), kWidth, kHeight, settings);
  settings.seed = 8;
  Renderer c(scene, testCamera(), kWidth, kHeight, settings);
  vpImage<unsigned char> a1, a2, b1, b2, c1;
  a.render(cMo, a1), a.render(cMo, a2);
  b.render(cMo, b1), b.render(cMo, b2);
  c.render(cMo, c1);
  EXPECT_TRUE(sameImage(a1, b1));
  EXPECT_TRUE(sameImage(a2, b2));
  EXPECT_FALSE(sameImage(a1, a2)) << "successive frames must draw successive noise";
  EXPECT_FALSE(sameImage(a1, c1)) << "another seed must give other noise";
}

TEST(Renderer, NoiseHasTheRequestedSigmaOnAFlatBackground) {
  const std::vector<Primitive> scene{testCylinder()};
  const vpHomogeneousMatrix cMo = pose(0, 0, 1, 0, 0, 0);
  RenderSettings settings;
  settings.noise_sigma = 4.0;
  Renderer noisy(scene, testCamera(), kWidth, kHeight, settings);
  vpImage<unsigned char> I;
  noisy.render(cMo, I);
  // Background region left of the cylinder (limb near u = 288).
  double sum = 0, sum2 = 0;
  int n = 0;
  for (unsigned i = 20; i < 460; ++i)
    for (unsigned j = 10; j < 250; ++j) {
      const double e = I[i][j] - kBackground;
      sum += e, sum2 += e * e, ++n;
    }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  EXPECT_NEAR(sigma, settings.noise_sigma, 0.1 * settings.noise_sigma);
}

TEST(Renderer, TexturedBackgroundIsDeterministicLowContrastAndNotFlat) {
  RenderSettings settings;
  settings.textured_background = true;
  settings.seed = 3;
  const vpImage<unsigned char> I = renderOnce({}, pose(0, 0, 1, 0, 0, 0), settings);
  const vpImage<unsigned char> J = renderOnce({}, pose(0, 0, 1, 0, 0, 0), settings);
  EXPECT_TRUE(sameImage(I, J));
  double sum = 0, sum2 = 0;
  unsigned char lo = 255, hi = 0;
  for (unsigned k = 0; k < I.getSize(); ++k) {
    lo = std::min(lo, I.bitmap[k]), hi = std::max(hi, I.bitmap[k]);
    sum += I.bitmap[k], sum2 += double(I.bitmap[k]) * I.bitmap[k];
  }
  const double mean = sum / I.getSize(), sigma = std::sqrt(sum2 / I.getSize() - mean * mean);
  EXPECT_GE(lo, kBackground - 15);
  EXPECT_LE(hi, kBackground + 15);
  EXPECT_GT(sigma, 2.0);
  EXPECT_NEAR(mean, kBackground, 5.0);
}

TEST(Renderer, LightGradientAddsLinearlyFromLeftToRight) {
  RenderSettings settings;
  settings.light_gradient = 40.0;
  const vpImage<unsigned char> I = renderOnce({}, pose(0, 0, 1, 0, 0, 0), settings);
  EXPECT_EQ(I[100][0], kBackground);
  EXPECT_EQ(I[100][kWidth - 1], kBackground + 40);
  EXPECT_EQ(I[100][kWidth / 2], std::lround(kBackground + 40.0 * (kWidth / 2) / (kWidth - 1)));
}

TEST(Renderer, PointIsADarkDiscOfItsRadiusCentredOnItsImage) {
  PointPrimitive point;
  point.position = {0.01, 0, 0};  // seen from 1 m: u = 328, v = 240; radius 1 cm = 8 px
  const vpImage<unsigned char> I = renderOnce({point}, pose(0, 0, 1, 0, 0, 0));
  EXPECT_EQ(I[240][328], Renderer::kDotGrey);
  EXPECT_EQ(I[240][328 + 6], Renderer::kDotGrey);
  EXPECT_EQ(I[240][328 + 10], kBackground);
  EXPECT_EQ(I[240][328 - 10], kBackground);
  // The covered area (background − grey, over the contrast) is the disc's π r² = 201 px², and its centroid the point's image.
  double area = 0, su = 0, sv = 0;
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      const double cover = (double(kBackground) - I[i][j]) / (kBackground - Renderer::kDotGrey);
      area += cover, su += cover * j, sv += cover * i;
    }
  EXPECT_NEAR(area, M_PI * 64, 0.02 * M_PI * 64);
  EXPECT_NEAR(su / area, 328.0, 0.02);
  EXPECT_NEAR(sv / area, 240.0, 0.02);
}

TEST(Renderer, LinesWithoutPlaneAndEllipsesAreNotDrawnAndImageIsResized) {
  LinePrimitive line;
  line.point = {0, 0, 0};
  line.direction = {0, 1, 0};
  const vpImage<unsigned char> I = renderOnce({line, EllipsePrimitive{}}, pose(0, 0, 1, 0, 0, 0));
  ASSERT_EQ(I.getWidth(), kWidth);
  ASSERT_EQ(I.getHeight(), kHeight);
  for (unsigned k = 0; k < I.getSize(); ++k) ASSERT_EQ(I.bitmap[k], kBackground);
}

TEST(Renderer, PrimitiveBehindTheCameraIsNotDrawn) {
  SpherePrimitive sphere;
  sphere.center = {0, 0, -2};
  const vpImage<unsigned char> I = renderOnce({sphere}, pose(0, 0, 1, 0, 0, 0));
  for (unsigned k = 0; k < I.getSize(); ++k) ASSERT_EQ(I.bitmap[k], kBackground);
}

TEST(Renderer, OpenCylinderSeenAlongItsAxisShowsItsInside) {
  CylinderPrimitive tube = testCylinder();
  tube.closed = false;
  tube.axis = {0, 0, 1};
  // Camera 1 m before the near end, looking down the axis: the centre pixel sees through.
  const vpImage<unsigned char> I = renderOnce({tube}, pose(0, 0, 1.4, 0, 0, 0));
  EXPECT_EQ(I[240][328 - 10], kBackground);
  tube.closed = true;
  const vpImage<unsigned char> J = renderOnce({tube}, pose(0, 0, 1.4, 0, 0, 0));
  EXPECT_EQ(J[240][320], Renderer::kAmbient + Renderer::kDiffuse);  // the end disc faces the light
}

}  // namespace
}  // namespace primservo
