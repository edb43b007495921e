// A cylinder re-detected from one limb has its other limb placed where the
// lost cylinder's width puts it (AutoDetect.cpp, oneLimbAndTheOther); the
// tracker's first search then finds that limb. Found farther from the seen
// limb's angle than a cylinder's limbs converge (LimbPair.h), it is another
// edge, and the start is refused (LineTracker.cpp, init): on a hand-held
// variant the placed limb came out 18° off and was tracked 32 px from the limb.
// Found on too short a stretch of edge to fix its angle, it is judged as any
// limb is on the frames after (LineTracker.cpp, judgeAngle): a hand-held
// variant's placed limb, 6 sites over 30 px, was logged 5.2° off.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "LimbPair.h"
#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

/// A bright (200) band on dark (50): its left side straight at u = 100, its
/// right side through (160, 150) turned `turn_deg` from the vertical
/// (anti-aliased along the rows).
vpImage<unsigned char> band(double turn_deg) {
  vpImage<unsigned char> I(300, 300, 50);
  const double slope = std::tan(turn_deg * M_PI / 180);
  for (unsigned i = 0; i < 300; ++i) {
    const double right = 160 + slope * (static_cast<double>(i) - 150);
    for (unsigned j = 0; j < 300; ++j) {
      const double inside = std::clamp(j + 0.5 - 100, 0.0, 1.0) * std::clamp(right - (j - 0.5), 0.0, 1.0);
      I[i][j] = static_cast<unsigned char>(std::lround(50 + 150 * inside));
    }
  }
  return I;
}

/// A bright (200) region on dark (50) right of u = 100, its right side in view
/// only on rows first_row … last_row (below and above, the region reaches the
/// image's right border): at u = 160, jagged ±1.5 px in steps of 5 rows (an
/// edge over texture, its sites scattered about the limb).
vpImage<unsigned char> bandRightSideOnRows(int first_row, int last_row) {
  vpImage<unsigned char> I(300, 300, 50);
  for (unsigned i = 0; i < 300; ++i) {
    const bool seen = static_cast<int>(i) >= first_row && static_cast<int>(i) <= last_row;
    const double right = seen ? 160 + ((i / 5) % 2 == 0 ? 1.5 : -1.5) : 400;
    for (unsigned j = 0; j < 300; ++j)
      I[i][j] = (j >= 100 && j + 0.5 < right) ? 200 : 50;
  }
  return I;
}

/// The band's two sides as a seed: the left one seen, the right one placed
/// upright at u = 160 (where a width of 60 px puts it).
TrackerSeed seedWithPlacedLimb(int placed) {
  TrackerSeed seed;
  seed.lines = {{vpImagePoint(80, 100), vpImagePoint(220, 100)}, {vpImagePoint(80, 160), vpImagePoint(220, 160)}};
  seed.placed_line = placed;
  return seed;
}

std::string startOn(const vpImage<unsigned char> &I, const TrackerSeed &seed) {
  const vpCameraParameters cam(300, 300, 150, 150);
  auto tracker = makeLinesTracker(2, TrackerSpec{}, cam);
  try {
    tracker->init(I, seed);
  } catch (const TrackingLost &lost) {
    return lost.what();
  }
  return "";
}

TEST(PlacedLimb, FoundFartherOffTheSeenLimbThanLimbsConvergeIsRefused) {
  const std::string refused = startOn(band(18), seedWithPlacedLimb(1));
  EXPECT_NE(refused.find("the limb placed by its width was found"), std::string::npos) << "'" << refused << "'";
}

TEST(PlacedLimb, FoundWithinTheConvergenceItStarts) {
  EXPECT_EQ(startOn(band(4), seedWithPlacedLimb(1)), "");
  // Two limbs both seen are not judged so (a close tube's limbs may converge more).
  EXPECT_EQ(startOn(band(18), seedWithPlacedLimb(-1)), "");
}

TEST(PlacedLimb, FoundOnTooShortAStretchToFixItsAngleIsRefused) {
  const std::string refused = startOn(bandRightSideOnRows(135, 165), seedWithPlacedLimb(1));
  EXPECT_NE(refused.find("do not fix its angle"), std::string::npos) << "'" << refused << "'";
}

TEST(PlacedLimb, FoundAlongTheWholeLimbItStartsThoughJagged) {
  EXPECT_EQ(startOn(bandRightSideOnRows(0, 299), seedWithPlacedLimb(1)), "");
  // A limb seen (detected) is judged on the frames after, not at its start.
  EXPECT_EQ(startOn(bandRightSideOnRows(135, 165), seedWithPlacedLimb(-1)), "");
}

}  // namespace
}  // namespace primservo
