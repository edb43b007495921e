// A cylinder's limbs converge to its axis's vanishing point: the angle between
// them changes slowly as the camera moves, and not at all when it turns about
// its optical axis. A limb whose angle changes on its own by more than 4° in
// one frame has been taken by another edge (LineTracker.cpp,
// judgeConvergence): on a hand-held variant one limb went 8.9° off in a frame,
// under the innovation gate's 9.75°, and was logged tracked 17 px off.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(300, 300, 150, 150);

/// A bright (200) band on dark (50) between two sides through (100, 150) and
/// (160, 150), turned from the vertical by `left_deg` and `right_deg`
/// (4 x 4 supersampled).
vpImage<unsigned char> band(double left_deg, double right_deg) {
  vpImage<unsigned char> I(300, 300);
  const double tl = std::tan(left_deg * M_PI / 180), tr = std::tan(right_deg * M_PI / 180);
  for (unsigned i = 0; i < 300; ++i)
    for (unsigned j = 0; j < 300; ++j) {
      int inside = 0;
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q) {
          const double u = j + (q + 0.5) / 4 - 0.5, v = i + (p + 0.5) / 4 - 0.5;
          inside += u > 100 + tl * (v - 150) && u < 160 + tr * (v - 150);
        }
      I[i][j] = static_cast<unsigned char>(std::lround(50 + 150 * inside / 16.0));
    }
  return I;
}

std::string trackInto(const vpImage<unsigned char> &next) {
  TrackerSeed seed;
  seed.lines = {{vpImagePoint(80, 100), vpImagePoint(220, 100)}, {vpImagePoint(80, 160), vpImagePoint(220, 160)}};
  auto tracker = makeLinesTracker(2, TrackerSpec{}, kCamera);
  tracker->init(band(0, 0), seed);
  try {
    tracker->track(next, TrackGuide{});
  } catch (const TrackingLost &lost) {
    return lost.what();
  }
  return "";
}

TEST(LimbConvergence, ALimbThatTurnsOnItsOwnIsRefused) {
  const std::string refused = trackInto(band(0, 7));
  EXPECT_NE(refused.find("the angle between its limbs changed"), std::string::npos) << "'" << refused << "'";
}

TEST(LimbConvergence, BothLimbsTurningTogetherOrSlowlyApartAreTracked) {
  EXPECT_EQ(trackInto(band(6, 6)), "");  // the camera turned about its optical axis
  EXPECT_EQ(trackInto(band(-1, 1)), "");  // the convergence changed by 2°: the camera moved along the axis
}

}  // namespace
}  // namespace primservo
