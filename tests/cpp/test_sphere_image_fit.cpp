// The sphere-image fit of app/track/SphereImageFit.cpp: the ellipse of a cone
// against points built on the cone itself (not through ViSP), the fit on an
// exact arc of a third of the contour from a poor start, and on noisy arcs
// against the general ellipse fit, which that arc leaves ill-conditioned.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "SphereImageFit.h"
#include "SubpixelEdges.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(480, 480, 192, 144);

/// Pixels where rays on the cone (axis through (x, y, 1), half-angle α) meet
/// the image, for contour parameters t1 … t2.
std::vector<vpImagePoint> coneContour(const SphereCone &c, double t1, double t2, int count, double sigma = 0,
                                      unsigned seed = 1) {
  const double n = std::sqrt(c.x * c.x + c.y * c.y + 1);
  const double a[3] = {c.x / n, c.y / n, 1 / n};
  // e1 ⟂ a in the plane of a and x; e2 = a × e1.
  double e1[3] = {1 - a[0] * a[0], -a[0] * a[1], -a[0] * a[2]};
  const double m = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (double &v : e1) v /= m;
  const double e2[3] = {a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2], a[0] * e1[1] - a[1] * e1[0]};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<vpImagePoint> points;
  for (int k = 0; k < count; ++k) {
    const double t = t1 + (t2 - t1) * k / (count - 1);
    double r[3];
    for (int i = 0; i < 3; ++i)
      r[i] = std::cos(c.half_angle) * a[i] + std::sin(c.half_angle) * (std::cos(t) * e1[i] + std::sin(t) * e2[i]);
    vpImagePoint p;
    p.set_uv(kCamera.get_u0() + kCamera.get_px() * r[0] / r[2] + (sigma > 0 ? noise(rng) : 0),
             kCamera.get_v0() + kCamera.get_py() * r[1] / r[2] + (sigma > 0 ? noise(rng) : 0));
    points.push_back(p);
  }
  return points;
}

/// (p − c)ᵀ Σ⁻¹ (p − c) for an ellipse of centre c and moments Σ = n_ij: 4 on its contour.
double conic(const ImageEllipse &e, double x, double y) {
  const double det = e.n20 * e.n02 - e.n11 * e.n11, dx = x - e.xc, dy = y - e.yc;
  return (e.n02 * dx * dx - 2 * e.n11 * dx * dy + e.n20 * dy * dy) / det;
}

double centreErrorPx(const ImageEllipse &a, const ImageEllipse &b) {
  return kCamera.get_px() * std::hypot(a.xc - b.xc, a.yc - b.yc);
}

const SphereCone kCone{0.25, -0.1, std::asin(0.05 / 0.9)};  // a 5 cm sphere 0.9 m away, off-axis

TEST(SphereImageFit, TheConesEllipsePassesThroughTheConesRays) {
  const ImageEllipse e = ellipseFromCone(kCone);
  for (const auto &p : coneContour(kCone, 0, 2 * M_PI, 36)) {
    const double x = (p.get_u() - kCamera.get_u0()) / kCamera.get_px(), y = (p.get_v() - kCamera.get_v0()) / kCamera.get_py();
    EXPECT_NEAR(conic(e, x, y), 4.0, 1e-9);
  }
  // Off-axis the image is elongated along the direction of its centre (radially).
  EXPECT_GT(e.n20, e.n02);
}

TEST(SphereImageFit, AThirdOfAnExactContourGivesTheWholeEllipseFromAPoorStart) {
  const ImageEllipse truth = ellipseFromCone(kCone);
  ImageEllipse start = truth;
  start.xc += 6 / kCamera.get_px(), start.yc -= 4 / kCamera.get_px();
  start.n20 *= 1.3, start.n02 *= 0.8;
  const auto fit = fitSphereImage(coneContour(kCone, 0.3, 0.3 + 2 * M_PI / 3, 120), kCamera, start);
  ASSERT_TRUE(fit);
  EXPECT_LT(centreErrorPx(*fit, truth), 1e-6);
  EXPECT_NEAR(fit->n20 / truth.n20, 1, 1e-6);
  EXPECT_NEAR(fit->n02 / truth.n02, 1, 1e-6);
  EXPECT_NEAR(fit->n11, truth.n11, 1e-6 * truth.n20);
}

TEST(SphereImageFit, OnANoisyArcItStaysWhereTheGeneralEllipseFitDrifts) {
  // 40 % of the contour with σ = 0.3 px of noise: what a sphere cut by the border leaves.
  const ImageEllipse truth = ellipseFromCone(kCone);
  std::vector<double> sphere_errors, general_errors;
  for (unsigned trial = 0; trial < 40; ++trial) {
    const auto points = coneContour(kCone, 1.0, 1.0 + 0.8 * M_PI, 100, 0.3, trial + 1);
    const auto general = fitEllipse(points, kCamera, EllipseSolver::opencv);
    const auto sphere = fitSphereImage(points, kCamera, general ? *general : truth);
    ASSERT_TRUE(sphere && general);
    sphere_errors.push_back(centreErrorPx(*sphere, truth));
    general_errors.push_back(centreErrorPx(*general, truth));
  }
  std::sort(sphere_errors.begin(), sphere_errors.end());
  std::sort(general_errors.begin(), general_errors.end());
  EXPECT_LT(sphere_errors.back(), 0.5);
  EXPECT_LT(sphere_errors[20], general_errors[20] / 2) << "median centre error: sphere " << sphere_errors[20]
                                                         << " px, general " << general_errors[20] << " px";
}

TEST(SphereImageFit, TooFewPointsGiveNothing) {
  const ImageEllipse truth = ellipseFromCone(kCone);
  EXPECT_FALSE(fitSphereImage(coneContour(kCone, 0, 1, 3), kCamera, truth));
  EXPECT_FALSE(fitSphereImage({}, kCamera, truth));
}

}  // namespace
}  // namespace primservo
