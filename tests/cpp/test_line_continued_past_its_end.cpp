// ViSP's sites run on past a line's end onto another edge that continues it,
// nearly in line and then turning away, with the same contrast
// (mbt-depth/Castle-simu: the tower's edge and a block's edge below it): the
// fit lies between the two, its median site over a pixel off, and the line
// follows the other edge away until it is lost. The sites most edge points lie
// on win when the rest lie beyond their ends (LineTracker.cpp,
// continuesPastItsEnd; PixelLines.h, pointsOffLine).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>

#include "PixelLines.h"
#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

constexpr unsigned kSize = 300;
constexpr double kEdgeRow = 150.5;  // the line: grey 60 above, 160 below, columns 0 to kKinkColumn
constexpr double kKinkColumn = 170;  // from here the other edge, turned by `turn_deg`, continues it
const vpCameraParameters kCamera(300, 300, 150, 150);

/// The edge's row at column u: the line's up to the kink, the other edge's beyond.
double edgeRow(double u, double turn_deg) {
  return u < kKinkColumn ? kEdgeRow : kEdgeRow + (u - kKinkColumn) * std::tan(vpMath::rad(turn_deg));
}

vpImage<unsigned char> image(double turn_deg) {
  vpImage<unsigned char> I(kSize, kSize);
  for (unsigned i = 0; i < kSize; ++i)
    for (unsigned j = 0; j < kSize; ++j) {
      const double below = std::clamp(i + 0.5 - edgeRow(j + 0.5, turn_deg), 0.0, 1.0);  // anti-aliased
      I[i][j] = static_cast<unsigned char>(std::lround(60 + 100 * below));
    }
  return I;
}

/// The line's distance (pixels) from the line's own edge at its left end and at the kink.
double offEdge(const ImageLine &l) {
  double worst = 0;
  for (double u : {20.0, kKinkColumn}) {
    const double x = (u - kCamera.get_u0()) / kCamera.get_px();
    const double y = (l.rho - x * std::cos(l.theta)) / std::sin(l.theta);  // x cos θ + y sin θ = ρ
    worst = std::max(worst, std::fabs(kCamera.get_v0() + y * kCamera.get_py() - kEdgeRow));
  }
  return worst;
}

/// The line at row `row` (normalised ρ, θ of the camera).
ImageLine lineAtRow(double row) { return {(row - kCamera.get_v0()) / kCamera.get_py(), M_PI / 2}; }

TEST(LineContinuedPastItsEnd, StaysOnItsOwnEdgeWhenTheOtherTurnsAway) {
  TrackerSeed seed;
  seed.lines = {{vpImagePoint(kEdgeRow, 30), vpImagePoint(kEdgeRow, 150)}};
  auto tracker = makeLinesTracker(1, TrackerSpec{}, kCamera);
  tracker->init(image(0), seed);
  ASSERT_LT(offEdge(tracker->measurement().lines[0]), 0.5);
  // While the other edge is in line, the sites run on along it to the border.
  TrackGuide guide;
  guide.range = 24;  // the default tracker.range
  guide.retry_range = 48;
  for (int frame = 0; frame < 6; ++frame) ASSERT_NO_THROW(tracker->track(image(0), guide));
  // Then it turns 5 deg away, and the prediction (made from frames the other
  // edge had pulled) lies 4 px towards it: the fit between the two edges is
  // nearer to it than the line is (2.6-2.9 px off the edge without the rule).
  guide.predicted = ImageMeasurement{};
  guide.predicted->lines = {lineAtRow(kEdgeRow + 4)};
  for (int frame = 0; frame < 3; ++frame) {
    ASSERT_NO_THROW(tracker->track(image(5), guide)) << "frame " << frame << " after the turn is lost";
    EXPECT_LT(offEdge(tracker->measurement().lines[0]), 0.5) << "frame " << frame << " after the turn";
  }
}

TEST(PointsOffLine, CountsThoseBeyondTheEndsOfThePointsOnIt) {
  const ImageLine row{0, M_PI / 2};  // y = 0: the image row v = 150
  std::vector<vpImagePoint> points;
  for (int u = 20; u <= 100; u += 10) points.emplace_back(150, u);            // 9 on it
  points.emplace_back(153, 60);                                               // 1 off it, among them
  for (int u = 110; u <= 150; u += 10) points.emplace_back(150 + (u - 100) * 0.2, u);  // 5 beyond, 2-10 px off
  const PointsOffLine off = pointsOffLine(kCamera, row, points, 1.0);
  EXPECT_EQ(off.off, 6u);  // the one among them (3 px off) and the five beyond
  EXPECT_EQ(off.beyond, 5u);
}

}  // namespace
}  // namespace primservo
