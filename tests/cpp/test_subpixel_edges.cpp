// The sub-pixel refinement and the refits of app/track/SubpixelEdges.cpp:
// the ellipse fit against exact ellipses (both solvers, and the normal
// equations against OpenCV's on noisy edges), and the edge point of a step edge of
// known sub-pixel position well inside the image (samples taken without
// bounds checks), along a slanted normal, and near the border (with them).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>

#include "SubpixelEdges.h"

namespace primservo {
namespace {

struct Ellipse {
  double uc, vc, a, b, phi;  // pixels, semi-axes, major axis angle (rad)
  vpImagePoint at(double t) const {
    const double x = a * std::cos(t), y = b * std::sin(t);
    vpImagePoint p;
    p.set_uv(uc + std::cos(phi) * x - std::sin(phi) * y, vc + std::sin(phi) * x + std::cos(phi) * y);
    return p;
  }
  // Moments of the filled ellipse: Σ = R diag(a², b²) Rᵀ / 4.
  double n20() const { return (a * a * std::pow(std::cos(phi), 2) + b * b * std::pow(std::sin(phi), 2)) / 4; }
  double n11() const { return (a * a - b * b) * std::sin(phi) * std::cos(phi) / 4; }
  double n02() const { return (a * a * std::pow(std::sin(phi), 2) + b * b * std::pow(std::cos(phi), 2)) / 4; }
};

// Unit camera: normalised coordinates are pixels, so the fit's output reads in pixels.
const vpCameraParameters kPixels(1, 1, 0, 0);

std::vector<vpImagePoint> arc(const Ellipse &e, double t1, double t2, int count, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<vpImagePoint> points;
  for (int k = 0; k < count; ++k) {
    vpImagePoint p = e.at(t1 + (t2 - t1) * k / (count - 1));
    p.set_uv(p.get_u() + noise(rng), p.get_v() + noise(rng));
    points.push_back(p);
  }
  return points;
}

TEST(SubpixelEdges, EllipseFitRecoversAnExactEllipseWholeAndOnAnArc) {
  const Ellipse e{320.5, 241.25, 80, 45, 0.3};
  for (const auto &[t1, t2] : {std::pair{0.0, 2 * M_PI * 59 / 60}, std::pair{0.2, 0.2 + 100 * M_PI / 180}}) {
    const auto fit = fitEllipse(arc(e, t1, t2, 60, 0, 1), kPixels);
    ASSERT_TRUE(fit);
    // OpenCV fits in float: exact to its rounding.
    EXPECT_NEAR(fit->xc, e.uc, 1e-3);
    EXPECT_NEAR(fit->yc, e.vc, 1e-3);
    EXPECT_NEAR(fit->n20, e.n20(), 1e-4 * e.n20());
    EXPECT_NEAR(fit->n11, e.n11(), 1e-4 * e.n20());
    EXPECT_NEAR(fit->n02, e.n02(), 1e-4 * e.n20());
  }
}

TEST(SubpixelEdges, NormalEquationsSolveTheSameFitAsOpenCvOnAWholeContour) {
  const Ellipse e{300, 200, 60, 40, -0.7};
  // Exact: to double rounding (OpenCV's float fit only to 1e-3 px, above).
  const auto exact = fitEllipse(arc(e, 0, 2 * M_PI * 71 / 72, 72, 0, 1), kPixels, EllipseSolver::normal_equations);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->xc, e.uc, 1e-8);
  EXPECT_NEAR(exact->yc, e.vc, 1e-8);
  EXPECT_NEAR(exact->n20 + exact->n02, e.n20() + e.n02(), 1e-8 * (e.n20() + e.n02()));
  // Noisy edges (σ = 0.1 px, none beyond the outlier limit): OpenCV's ellipse, to its float rounding.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto points = arc(e, 0, 2 * M_PI * 71 / 72, 72, 0.1, seed);
    const auto ours = fitEllipse(points, kPixels, EllipseSolver::normal_equations);
    const auto opencv = fitEllipse(points, kPixels, EllipseSolver::opencv);
    ASSERT_TRUE(ours && opencv);
    EXPECT_NEAR(ours->xc, opencv->xc, 1e-3) << seed;
    EXPECT_NEAR(ours->yc, opencv->yc, 1e-3) << seed;
    EXPECT_NEAR(ours->n20, opencv->n20, 1e-4 * opencv->n20) << seed;
    EXPECT_NEAR(ours->n11, opencv->n11, 1e-4 * opencv->n20) << seed;
    EXPECT_NEAR(ours->n02, opencv->n02, 1e-4 * opencv->n20) << seed;
    EXPECT_LT(std::hypot(ours->xc - e.uc, ours->yc - e.vc), 0.1) << seed;
  }
}

TEST(SubpixelEdges, EllipseFitRefusesTooFewPoints) {
  const Ellipse e{300, 200, 60, 40, 0};
  for (const auto solver : {EllipseSolver::opencv, EllipseSolver::normal_equations}) {
    EXPECT_FALSE(fitEllipse(arc(e, 0, 1, 5, 0, 1), kPixels, solver));
    EXPECT_TRUE(fitEllipse(arc(e, 0, 3, 6, 0, 1), kPixels, solver));
  }
}

/// A vertical step edge at u = edge (area coverage), 60 → 180 grey levels.
vpImage<unsigned char> stepImage(double edge, unsigned width = 64, unsigned height = 48) {
  vpImage<unsigned char> I(height, width);
  for (unsigned i = 0; i < height; ++i)
    for (unsigned j = 0; j < width; ++j) {
      const double covered = std::clamp(j + 0.5 - edge, 0.0, 1.0);  // fraction of pixel j right of the edge
      I[i][j] = static_cast<unsigned char>(std::lround(60 + 120 * covered));
    }
  return I;
}

TEST(SubpixelEdges, EdgePointOfAStepEdgeInsideAndNearTheBorder) {
  for (const double edge : {20.3, 31.75, 40.5}) {
    const auto I = stepImage(edge);
    // Pixel centres are at integer u: the 50 % level is crossed at u = edge.
    const auto p = refineEdgePoint(I, vpImagePoint(24, std::round(edge)), 1, 0);
    ASSERT_TRUE(p) << edge;
    EXPECT_NEAR(p->get_u(), edge, 0.1) << edge;  // a sharp step: linear between two pixels
    EXPECT_NEAR(p->get_v(), 24, 1e-12) << edge;
  }
  // Near the border the profile leaves the image: refused, or found on the replicated border.
  const auto I = stepImage(4.4);
  EXPECT_FALSE(refineEdgePoint(I, vpImagePoint(24, 4), 1, 0));
  const auto replicated = refineEdgePoint(I, vpImagePoint(24, 4), 1, 0, 3, BeyondBorder::replicate);
  ASSERT_TRUE(replicated);
  EXPECT_NEAR(replicated->get_u(), 4.4, 0.05);
}

/// A step edge blurred by motion over `width` pixels (a linear ramp from 60 to
/// 180 centred on u = centre, its 50 % level), with a bump of `bump` grey
/// levels on the ramp at u = bump_at: the gradient peak moves there.
vpImage<unsigned char> blurredStepImage(double centre, double width, int bump_at, int bump) {
  vpImage<unsigned char> I(48, 64);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      const double ramp = std::clamp((j - centre) / width + 0.5, 0.0, 1.0);
      I[i][j] = static_cast<unsigned char>(std::lround(60 + 120 * ramp + (static_cast<int>(j) == bump_at ? bump : 0)));
    }
  return I;
}

TEST(SubpixelEdges, EdgePointOfAMotionBlurredEdgeIsItsMidGreyCrossingWhereverTheGradientPeaks) {
  // A moving edge blurred over 8 px: its gradient is flat along the ramp, and
  // texture or noise puts the peak anywhere on it. The levels must come from
  // beyond the ramp; taken 2-4 px from such a peak they lie on the ramp and
  // pull the crossing towards it (the hand-held sequences' fast frames).
  for (const double centre : {30.0, 30.4}) {
    for (const int side : {-1, 1}) {
      const int bump_at = static_cast<int>(std::lround(centre)) + 3 * side;
      const auto I = blurredStepImage(centre, 8, bump_at, side * 8);
      const auto p = refineEdgePoint(I, vpImagePoint(24, bump_at - side), 1, 0);
      ASSERT_TRUE(p) << centre << " " << side;
      EXPECT_NEAR(p->get_u(), centre, 0.15) << centre << " " << side;
    }
  }
  // Unblurred, the same edge is found as before (levels 2-4 px away).
  const auto sharp = refineEdgePoint(stepImage(30.4), vpImagePoint(24, 30), 1, 0);
  ASSERT_TRUE(sharp);
  EXPECT_NEAR(sharp->get_u(), 30.4, 0.1);
}

TEST(SubpixelEdges, EdgePointOfABlurredShadedLimbIsTheStepNotTheMidLevelCrossing) {
  // A limb: background 60, then the object from 100 rising 6 grey levels a
  // pixel (shading), blurred over 7 px by motion. The blur lifts the profile
  // where the slope meets the step, and the mid-level crossing moves 0.5-0.6 px
  // off the limb. The area under the profile keeps it to 0.3 px: what is left
  // is the area the blur carries across the window's sloped end, (6 − 0)·σ²/2
  // over the step of 40 with σ² = 3.5²/3 (an estimate of σ² from the profile
  // was tried, and too noisy on real frames to use).
  for (const double limb : {30.0, 30.35}) {
    vpImage<unsigned char> I(48, 64);
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      double sum = 0;
      const int n = 700;  // the box blur, integrated over the exposure
      for (int k = 0; k < n; ++k) {
        const double u = j - 3.5 + 7.0 * (k + 0.5) / n;
        sum += u < limb ? 60 : 100 + 6 * (u - limb);
      }
      for (unsigned i = 0; i < I.getHeight(); ++i) I[i][j] = static_cast<unsigned char>(std::lround(sum / n));
    }
    const auto p = refineEdgePoint(I, vpImagePoint(24, std::round(limb) + 1), 1, 0);
    ASSERT_TRUE(p) << limb;
    EXPECT_NEAR(p->get_u(), limb, 0.35) << limb;
  }
}

TEST(SubpixelEdges, EdgePointIsTheSameAlongAnyNormalDirectionInside) {
  // A slanted normal: the samples are interpolated (every sample inside: the unchecked path).
  const auto I = stepImage(30.25);
  const double nu = std::cos(0.2), nv = std::sin(0.2);
  const auto p = refineEdgePoint(I, vpImagePoint(24, 30), nu, nv);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->get_u(), 30.25, 0.1);
}

/// The angle (degrees) of a line's normal, on the branch near 0.
double normalDeg(const ImageLine &l) { return vpMath::deg(std::remainder(l.theta, M_PI)); }

TEST(SubpixelEdges, LineFitDropsAnEndSiteOnSomethingElseThatItsScatterHid) {
  // mire-2, frame 470, the square's left side tracked from a detection at frame
  // 400: 14 refined sites, the last (85.2, 136.1) 3 px off, on the corner. With
  // it the fit's normal is at -5.84°, 1° from the reference's -6.85°. Without
  // it, the top end (80.0, 64.1), where the side bends into the other corner,
  // is 1.09 px off the others' fit: both ends go, and the fit is at -7.00°.
  std::vector<vpImagePoint> sites;
  for (auto [u, v] : std::vector<std::pair<double, double>>{
           {85.5, 118.8}, {85.1, 113.8}, {84.5, 108.8}, {84.0, 103.9}, {83.3, 98.9}, {82.8, 94.1}, {82.1, 89.0},
           {81.2, 84.2}, {80.6, 79.1}, {80.0, 74.1}, {80.0, 64.1}, {85.9, 123.2}, {87.2, 131.9}, {85.2, 136.1}}) {
    vpImagePoint p;
    p.set_uv(u, v);
    sites.push_back(p);
  }
  const auto line = fitLine(sites, kPixels, ImageLine{72, vpMath::rad(-6)});
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(normalDeg(*line), -7.00, 0.01);
  EXPECT_NEAR(normalDeg(*line), -6.85, 0.2);
}

TEST(SubpixelEdges, LineFitKeepsTheEndsOfAnEdgeThatLieOnIt) {
  // 20 sites on a line with 0.2 px of noise, its ends included: none is dropped,
  // the fit is the total least squares of all of them.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<vpImagePoint> sites;
  for (int k = 0; k < 20; ++k) {
    vpImagePoint p;
    p.set_uv(100 + 0.1 * 5 * k + noise(rng), 20 + 5 * k);
    sites.push_back(p);
  }
  double mu = 0, mv = 0;
  for (const auto &p : sites) mu += p.get_u() / 20, mv += p.get_v() / 20;
  double suu = 0, suv = 0, svv = 0;
  for (const auto &p : sites) {
    const double du = p.get_u() - mu, dv = p.get_v() - mv;
    suu += du * du, suv += du * dv, svv += dv * dv;
  }
  const double all = std::remainder(0.5 * std::atan2(2 * suv, suu - svv) + M_PI / 2, M_PI);  // every site's normal
  const auto line = fitLine(sites, kPixels, ImageLine{90, 0});
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(std::remainder(line->theta, M_PI), all, 1e-9);
  // A site 0.8 px off at an end (under the 1 px floor) is kept too.
  sites.back().set_u(sites.back().get_u() + 0.8);
  const auto with_end = fitLine(sites, kPixels, ImageLine{90, 0});
  ASSERT_TRUE(with_end.has_value());
  EXPECT_GT(std::fabs(std::remainder(with_end->theta, M_PI) - all), 1e-4);  // it moved the fit: it was kept
}

/// The normal (degrees, modulo 180) of the total least squares line through all of `points`.
double everyPointNormalDeg(const std::vector<vpImagePoint> &points) {
  double mu = 0, mv = 0;
  for (const auto &p : points) mu += p.get_u() / points.size(), mv += p.get_v() / points.size();
  double suu = 0, suv = 0, svv = 0;
  for (const auto &p : points) {
    const double du = p.get_u() - mu, dv = p.get_v() - mv;
    suu += du * du, suv += du * dv, svv += dv * dv;
  }
  return vpMath::deg(std::remainder(0.5 * std::atan2(2 * suv, suu - svv) + M_PI / 2, M_PI));
}

std::vector<vpImagePoint> pixels(const std::vector<std::pair<double, double>> &uv) {
  std::vector<vpImagePoint> points;
  for (auto [u, v] : uv) {
    vpImagePoint p;
    p.set_uv(u, v);
    points.push_back(p);
  }
  return points;
}

TEST(SubpixelEdges, LineFitDropsAStretchPastAGapThatLiesOffTheOthers) {
  // mire-2 at half size (192 x 144), frame 238: the square's left side (nine
  // refined sites) and, 16 px past its top corner, two on the background's
  // edge above it. Each hides the other from the end site's test (and the
  // line has too few sites for it); fitted with them, the side turned 1.9°.
  const auto side = pixels({{19.5, 96.0}, {20.4, 91.1}, {21.4, 86.3}, {22.3, 83.0}, {23.2, 78.0}, {24.3, 72.6},
                            {25.2, 68.0}, {26.1, 63.8}, {27.3, 59.6}});
  auto sites = side;
  for (const auto &p : pixels({{32.4, 44.4}, {33.3, 39.5}})) sites.push_back(p);
  ASSERT_GT(std::fabs(everyPointNormalDeg(sites) - everyPointNormalDeg(side)), 1.5);
  const auto line = fitLine(sites, kPixels, ImageLine{0, vpMath::rad(-168)});
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(normalDeg(*line), everyPointNormalDeg(side), 1e-6);
}

TEST(SubpixelEdges, LineFitKeepsAStretchPastAGapThatLiesOnTheLine) {
  // A line seen on either side of an occluder: twelve sites, then 20 px with
  // none, then four more, all within 0.2 px of it. None is dropped.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<vpImagePoint> sites;
  for (int k = 0; k < 16; ++k) {
    const double v = 20 + 5 * k + (k >= 12 ? 20 : 0);
    vpImagePoint p;
    p.set_uv(100 + 0.2 * v + noise(rng), v);
    sites.push_back(p);
  }
  const auto line = fitLine(sites, kPixels, ImageLine{90, 0});
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(normalDeg(*line), everyPointNormalDeg(sites), 1e-6);
}

}  // namespace
}  // namespace primservo
