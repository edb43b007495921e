// An ellipse seen over half its contour (an occluder held over the rest) is
// free, in its fit, on the side without edges: one stray edge there (an
// occluder's corner) bends the fit, which then passes within a pixel of it,
// and the centre moves by pixels. withoutUnsupportedEdges (HalfContourFit.h)
// judges such an edge by the fit made without it.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "HalfContourFit.h"
#include "PixelEllipses.h"
#include "SubpixelEdges.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(600, 600, 192, 144);
constexpr double kUc = 170, kVc = 185, kA = 30, kB = 22;  // mire-2's disc: semi-axes 30 and 22 px
constexpr double kStepDeg = 6;                              // the default ellipse_sample_step

vpImagePoint onContour(double t_deg, double off_px = 0) {
  const double t = t_deg * M_PI / 180, x = kA * std::cos(t), y = kB * std::sin(t);
  const double nx = kB * std::cos(t), ny = kA * std::sin(t), norm = std::hypot(nx, ny);  // outward normal
  vpImagePoint p;
  p.set_uv(kUc + x + off_px * nx / norm, kVc + y + off_px * ny / norm);
  return p;
}

/// Edges every kStepDeg over parameters [from, to] (degrees) with σ = 0.1 px noise along the normal.
std::vector<vpImagePoint> arcEdges(double from, double to, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<vpImagePoint> edges;
  for (double t = from; t <= to + 1e-9; t += kStepDeg) edges.push_back(onContour(t, noise(rng)));
  return edges;
}

double centreErrorPx(const ImageEllipse &e) {
  const PixelEllipse p = toPixels(kCamera, e);
  return std::hypot(p.u - kUc, p.v - kVc);
}

TEST(HalfContourFit, AStrayEdgeInTheGapBendsTheFitAndIsDropped) {
  // The left half of the contour (what mire-2's disc shows with a bar over
  // its right half), and a bar's corner 2.5 px outside the contour at 40°.
  auto edges = arcEdges(90, 270);
  edges.push_back(onContour(40, 2.5));
  const auto all = fitEllipse(edges, kCamera, EllipseSolver::normal_equations);
  ASSERT_TRUE(all);
  // The fit bends to the stray: it passes within a pixel of it, and its centre is over a pixel off.
  EXPECT_LT(pixelDistance(toPixels(kCamera, *all), edges.back()), 1.0);
  EXPECT_GT(centreErrorPx(*all), 1.0);

  const size_t before = edges.size();
  const auto without = withoutUnsupportedEdges(edges, *all, kCamera, kStepDeg, 1.0);
  ASSERT_TRUE(without);
  EXPECT_EQ(edges.size(), before - 1);
  // The fit of the half contour alone (itself 0.4 px off: half a contour holds the far side loosely).
  EXPECT_NEAR(centreErrorPx(*without), centreErrorPx(*fitEllipse(arcEdges(90, 270), kCamera,
                                                                 EllipseSolver::normal_equations)), 1e-6);
}

TEST(HalfContourFit, TwoStraysSideBySideAreLeftOutTogether) {
  // Two strays side by side (each the other's neighbour along the contour):
  // the fit without one still bends to the other, so they go one by one.
  auto edges = arcEdges(90, 270);
  edges.push_back(onContour(36, 2.5));
  edges.push_back(onContour(44, 2.5));
  const auto all = fitEllipse(edges, kCamera, EllipseSolver::normal_equations);
  ASSERT_TRUE(all);
  EXPECT_GT(centreErrorPx(*all), 1.0);
  const size_t before = edges.size();
  const auto without = withoutUnsupportedEdges(edges, *all, kCamera, kStepDeg, 1.0);
  ASSERT_TRUE(without);
  EXPECT_EQ(edges.size(), before - 2);
  EXPECT_LT(centreErrorPx(*without), 0.6);
}

TEST(HalfContourFit, AContourWithEdgesAllRoundIsLeftAlone) {
  // Three quarters and more of the contour with edges: the fit is held on
  // every side, and the rule does not run (even with a stray among them).
  auto edges = arcEdges(0, 354);
  edges.push_back(onContour(40, 2.5));
  const auto all = fitEllipse(edges, kCamera, EllipseSolver::normal_equations);
  ASSERT_TRUE(all);
  const size_t before = edges.size();
  EXPECT_FALSE(withoutUnsupportedEdges(edges, *all, kCamera, kStepDeg, 1.0));
  EXPECT_EQ(edges.size(), before);
}

TEST(HalfContourFit, AHalfContourWithoutStraysKeepsEveryEdge) {
  auto edges = arcEdges(90, 270);
  const auto all = fitEllipse(edges, kCamera, EllipseSolver::normal_equations);
  ASSERT_TRUE(all);
  const size_t before = edges.size();
  EXPECT_FALSE(withoutUnsupportedEdges(edges, *all, kCamera, kStepDeg, 1.0));
  EXPECT_EQ(edges.size(), before);
  EXPECT_LT(centreErrorPx(*all), 0.6);
}

TEST(PixelEllipses, LargestGapIsTheLongestStretchWithoutAPoint) {
  PixelEllipse e;
  ImageEllipse n;
  n.xc = (kUc - 192) / 600, n.yc = (kVc - 144) / 600;
  // Semi-axes kA along u, kB along v: n20 = a²/4, n02 = b²/4 (pixels²), over px².
  n.n20 = kA * kA / 4 / (600.0 * 600), n.n02 = kB * kB / 4 / (600.0 * 600);
  e = toPixels(kCamera, n);
  EXPECT_NEAR(e.a, kA, 1e-9);
  EXPECT_NEAR(e.b, kB, 1e-9);
  EXPECT_NEAR(largestGap(e, arcEdges(90, 270)), (360 - 180) * M_PI / 180, 1e-2);
  EXPECT_NEAR(largestGap(e, arcEdges(0, 354)), kStepDeg * M_PI / 180, 1e-2);
  EXPECT_NEAR(e.parameterOf(onContour(130)), 130 * M_PI / 180, 1e-9);
  EXPECT_NEAR(pixelDistance(e, onContour(200, 1.5)), 1.5, 0.05);
}

}  // namespace
}  // namespace primservo
