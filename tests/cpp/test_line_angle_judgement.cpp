// A line is kept while its sites fix its angle (LineTracker.cpp, judgeLine):
// a short stretch of a ragged edge does not (a cylinder's limb with only its
// end in view, ten sites over 45 px beside the cap, came out 6° tilted and
// was followed so); the same edge over 200 px does.

#include <gtest/gtest.h>

#include <random>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

/// Dark (50) left of u = 150 + jitter on rows [top, bottom), light (200) elsewhere;
/// the jitter, ±`ragged` px, changes every 4 rows (a ragged, textured edge).
vpImage<unsigned char> raggedEdge(unsigned top, unsigned bottom, double ragged) {
  vpImage<unsigned char> I(300, 300, 200);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-ragged, ragged);
  double offset = 0;
  for (unsigned i = top; i < bottom; ++i) {
    if ((i - top) % 4 == 0) offset = jitter(rng);
    for (unsigned j = 0; j < 300; ++j) {
      const double covered = std::clamp(150 + offset - (j - 0.5), 0.0, 1.0);  // of the pixel left of the edge
      I[i][j] = static_cast<unsigned char>(std::lround(200 - 150 * covered));
    }
  }
  return I;
}

std::string trackOnce(const vpImage<unsigned char> &I, unsigned top, unsigned bottom) {
  const vpCameraParameters cam(300, 300, 150, 150);
  TrackerSpec settings;
  auto tracker = makeLinesTracker(1, settings, cam);
  TrackerSeed seed;
  vpImagePoint a(top + 2, 150), b(bottom - 3, 150);  // (i, j)
  seed.lines = {{a, b}};
  tracker->init(I, seed);
  try {
    tracker->track(I, TrackGuide{});
  } catch (const TrackingLost &lost) {
    return lost.what();
  }
  return "";
}

TEST(LineAngleJudgement, AShortRaggedStretchDoesNotFixTheAngle) {
  const std::string lost = trackOnce(raggedEdge(100, 145, 2.0), 100, 145);
  EXPECT_NE(lost.find("do not fix its angle"), std::string::npos) << "'" << lost << "'";
}

TEST(LineAngleJudgement, TheSameEdgeOverALongerStretchDoes) {
  EXPECT_EQ(trackOnce(raggedEdge(40, 260, 2.0), 40, 260), "");
  EXPECT_EQ(trackOnce(raggedEdge(100, 145, 0.0), 100, 145), "");  // short but straight
}

}  // namespace
}  // namespace primservo
