// An edge with the line's contrast that comes within the search range along
// part of a line, where the line's own edge weakens, takes that part's sites: the sites split between two
// edges and a fit through all of them lies between the two (mbt-depth/castel,
// the tower's roof edge at frame 18: 11 sites on the edge, 5 on the roof's
// bricks 20 px above, the fit 8 px off them all and the frame lost). The line
// most sites lie on is kept, refitted on them (LineTracker.cpp, measureLine).

#include <gtest/gtest.h>

#include <cmath>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>

#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

constexpr unsigned kSize = 300;
constexpr double kEdgeRow = 150.5;  // the line: grey 90 above, 130 below
const vpCameraParameters kCamera(300, 300, 150, 150);

/// The line's edge across the whole image; with `second_from` > 0, from that
/// column to the right border the line's edge is weaker (25 grey levels) and
/// another edge of the line's first contrast (40, darker above) lies `gap` rows
/// above it. ViSP 3.5.0's sites take the candidate whose contrast is nearest
/// their last one (vpMeSite::track), not the strongest: that other edge.
vpImage<unsigned char> edges(unsigned second_from, double gap) {
  vpImage<unsigned char> I(kSize, kSize);
  for (unsigned i = 0; i < kSize; ++i)
    for (unsigned j = 0; j < kSize; ++j) {
      const double below = std::clamp(i + 0.5 - kEdgeRow, 0.0, 1.0);  // anti-aliased along the columns
      const bool split = second_from > 0 && j >= second_from;
      double grey = 90 + (split ? 25 : 40) * below;
      if (split) grey -= 40 * std::clamp(kEdgeRow - gap - (i - 0.5), 0.0, 1.0);
      I[i][j] = static_cast<unsigned char>(std::lround(grey));
    }
  return I;
}

/// The line's distance (pixels) from the edge at its left and right ends.
double offEdge(const ImageLine &l) {
  double worst = 0;
  for (double u : {20.0, 280.0}) {
    const double x = (u - kCamera.get_u0()) / kCamera.get_px();
    // x cos θ + y sin θ = ρ at that column.
    const double y = (l.rho - x * std::cos(l.theta)) / std::sin(l.theta);
    const double v = kCamera.get_v0() + y * kCamera.get_py();
    worst = std::max(worst, std::fabs(v - kEdgeRow));
  }
  return worst;
}

TEST(LineSplitSites, StaysOnTheEdgeMostSitesLieOn) {
  TrackerSeed seed;
  seed.lines = {{vpImagePoint(kEdgeRow, 15), vpImagePoint(kEdgeRow, 285)}};
  auto tracker = makeLinesTracker(1, TrackerSpec{}, kCamera);
  tracker->init(edges(0, 0), seed);
  ASSERT_LT(offEdge(tracker->measurement().lines[0]), 0.5);
  // The right 40 % of the line weakens, and another edge with its contrast lies 8 px above (in range).
  ASSERT_NO_THROW(tracker->track(edges(180, 8), TrackGuide{})) << "the frame is lost";
  EXPECT_LT(offEdge(tracker->measurement().lines[0]), 0.5);
  // And the line holds when the other edge goes.
  ASSERT_NO_THROW(tracker->track(edges(0, 0), TrackGuide{}));
  EXPECT_LT(offEdge(tracker->measurement().lines[0]), 0.5);
}

}  // namespace
}  // namespace primservo
