// A line's sites are not in order along it: vpMeLine::seekExtremities
// (ViSP 3.5.0) appends the sites it adds at either end to the back of the
// list, so the list's first and last sites may lie side by side. The extent
// of a line's points is read along the line (PixelLines.h, extentAlong), and
// the judgements made over it (the consensus of split sites, its gap to the
// prediction) see the whole line: with the list's ends, a consensus turned
// 1.8° off the prediction lay within 0.83 px of it over a 15 px "extent" and
// put a hand-held limb 1.8° off.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "PixelLines.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(300, 300, 150, 150);
const ImageLine kRow150{0, M_PI / 2};  // the image row v = 150

vpImagePoint at(double u, double v) {
  vpImagePoint p;
  p.set_uv(u, v);
  return p;
}

TEST(ExtentAlong, IsTheFirstAndLastPointAlongTheLineNotInTheList) {
  // ViSP's order after a frame: the sites kept, in order, then three added
  // beyond one end, then three beyond the other.
  std::vector<vpImagePoint> sites;
  for (double u = 60; u <= 200; u += 10) sites.push_back(at(u, 150));
  for (double u : {50.0, 40.0, 30.0}) sites.push_back(at(u, 150.2));
  for (double u : {210.0, 220.0, 230.0}) sites.push_back(at(u, 149.8));
  const auto extent = extentAlong(kCamera, kRow150, sites);
  EXPECT_DOUBLE_EQ(std::fmin(extent[0].get_u(), extent[1].get_u()), 30.0);
  EXPECT_DOUBLE_EQ(std::fmax(extent[0].get_u(), extent[1].get_u()), 230.0);
  // The list's own first and last sites are 170 px apart, not 200.
  EXPECT_NEAR(vpImagePoint::distance(sites.front(), sites.back()), 170.0, 0.01);
}

TEST(BestSupportedLine, OfLinesAlikeInSupportTakesTheNearestOverThePointsWholeExtent) {
  // Two lines with 8 points each: A parallel to `near` (row 150) 1.2 px off
  // it, B through (60, 150) turned 15° from it. Over the points' extent (u =
  // 0 … 120) A is the nearer (1.2 px against 16); at u = 57 and 59, where
  // the list's first and last points lie, B is (0.8 px).
  const double tilt = std::tan(15 * M_PI / 180);
  auto onA = [](double u) { return at(u, 151.2); };
  auto onB = [&](double u) { return at(u, 150 + (u - 60) * tilt); };
  std::vector<vpImagePoint> points{onB(57)};
  for (double u : {10.0, 20.0, 30.0, 40.0, 100.0, 105.0, 110.0, 120.0}) points.push_back(onA(u));
  for (double u : {0.0, 10.0, 20.0, 110.0, 115.0, 120.0}) points.push_back(onB(u));
  points.push_back(onB(59));
  ASSERT_EQ(support(kCamera, lineThrough(kCamera, onA(10), onA(120)), points, 1.0), 8u);
  ASSERT_EQ(support(kCamera, lineThrough(kCamera, onB(0), onB(120)), points, 1.0), 8u);

  const auto best = bestSupportedLine(kCamera, points, kRow150, 1.0, 5.0, 6);
  ASSERT_TRUE(best.has_value());
  EXPECT_LT(pixelDistance(kCamera, *best, onA(10)), 0.01);
  EXPECT_LT(pixelDistance(kCamera, *best, onA(120)), 0.01);
}

}  // namespace
}  // namespace primservo
