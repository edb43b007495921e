// Which near-parallel edges can be a cylinder's two limbs (app/track/LimbPair.cpp)
// and what the detector takes for one (Detector::findLimbs): real scenes hold
// longer pairs of parallel edges than the cylinder (a table's edges, a step
// from dark to mid-grey to light) whose sides do not enclose one object.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "AutoDetect.h"
#include "DetectedSegment.h"
#include "LimbPair.h"

namespace primservo {
namespace {

const auto segment = segmentBetween;

/// Columns [from, to) of rows [top, bottom) painted `grey` (area coverage at the column ends).
void paintColumns(vpImage<unsigned char> &I, double from, double to, unsigned top, unsigned bottom, int grey) {
  for (unsigned j = 0; j < I.getWidth(); ++j) {
    const double covered = std::clamp(std::min(j + 0.5, to) - std::max(j - 0.5, from), 0.0, 1.0);
    if (covered <= 0) continue;
    for (unsigned i = top; i < bottom && i < I.getHeight(); ++i)
      I[i][j] = static_cast<unsigned char>(std::lround(I[i][j] + (grey - I[i][j]) * covered));
  }
}

TEST(LimbPair, SegmentsFaceEachOtherOverTheirCommonLength) {
  EXPECT_NEAR(facingFraction(segment(10, 0, 10, 100), segment(40, 0, 40, 100)), 1.0, 1e-9);
  EXPECT_NEAR(facingFraction(segment(10, 0, 10, 100), segment(40, 50, 40, 150)), 0.5, 1e-9);
  EXPECT_NEAR(facingFraction(segment(10, 0, 10, 100), segment(40, 120, 40, 220)), 0.0, 1e-9);
  // The shorter one wholly beside the longer.
  EXPECT_NEAR(facingFraction(segment(10, 0, 10, 200), segment(40, 150, 40, 50)), 1.0, 1e-9);
}

TEST(LimbPair, ACylindersInsideDiffersTheSameWayFromBothOutsides) {
  vpImage<unsigned char> I(120, 200, 200);
  paintColumns(I, 60, 90, 0, 120, 70);  // a dark bar (a tube) on a light background
  EXPECT_TRUE(sameInsideContrast(I, segment(60, 10, 60, 110), segment(90, 10, 90, 110), 5));
  // A staircase, dark | mid | light: between its two edges is darker than the
  // right and lighter than the left. Not one object.
  vpImage<unsigned char> stairs(120, 200, 200);
  paintColumns(stairs, -10, 60, 0, 120, 40);
  paintColumns(stairs, 60, 90, 0, 120, 120);
  EXPECT_FALSE(sameInsideContrast(stairs, segment(60, 10, 60, 110), segment(90, 10, 90, 110), 5));
  // A faint object: under the contrast asked for.
  vpImage<unsigned char> faint(120, 200, 100);
  paintColumns(faint, 60, 90, 0, 120, 103);
  EXPECT_FALSE(sameInsideContrast(faint, segment(60, 10, 60, 110), segment(90, 10, 90, 110), 5));
}

TEST(LimbPair, APointOnTheCylinderLiesBetweenItsLimbs) {
  const DetectedLine left = segment(60, 10, 60, 110), right = segment(90, 10, 90, 110);
  EXPECT_TRUE(liesBetween(left, right, 75, 60));
  EXPECT_TRUE(liesBetween(right, left, 75, 60));
  EXPECT_FALSE(liesBetween(left, right, 50, 60));   // outside, on the left
  EXPECT_FALSE(liesBetween(left, right, 100, 60));  // outside, on the right
  EXPECT_FALSE(liesBetween(left, right, 75, 115));  // beyond the facing part
}

TEST(LimbPair, TheDetectorTakesTheTubeNotALongerStaircase) {
  // A bright tube 200 rows long on the left, a staircase 300 rows long on the
  // right (background 120 | 60 | 0, top to bottom): its edges are the longest pair.
  vpImage<unsigned char> I(300, 400, 120);
  paintColumns(I, 250, 410, 0, 300, 60);
  paintColumns(I, 300, 410, 0, 300, 0);
  paintColumns(I, 60, 100, 50, 250, 220);
  Detector detector(I);
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findLimbs({}, description, record);
  ASSERT_EQ(seed.lines.size(), 2u);
  double us[2];
  for (int k = 0; k < 2; ++k) us[k] = 0.5 * (seed.lines[k][0].get_u() + seed.lines[k][1].get_u());
  EXPECT_NEAR(std::min(us[0], us[1]), 60, 2) << description;
  EXPECT_NEAR(std::max(us[0], us[1]), 100, 2) << description;
  // Pointed at the tube from its inside: the same.
  DetectionHint hint;
  vpImagePoint inside;
  inside.set_uv(80, 150);
  hint.near = {inside};
  Detector again(I);
  const TrackerSeed pointed = again.findLimbs(hint, description, record);
  EXPECT_NEAR(0.5 * (pointed.lines[0][0].get_u() + pointed.lines[1][0].get_u()), 80, 3) << description;
}

TEST(LimbPair, ACylinderSeenByOneLimbIsReDetectedWithTheOtherWhereItsWidthPutsIt) {
  // A bright tube (cols 100-140) whose right limb is too faint for Canny (a
  // 3-grey step: motion blur spreads it); after a loss the expected limbs are
  // u = 100 and u = 140 (pixels: normalised coordinates are pixels here).
  vpImage<unsigned char> I(240, 320, 60);
  paintColumns(I, 100, 140, 20, 220, 200);
  paintColumns(I, 140, 320, 20, 220, 197);  // beyond the right limb, nearly the tube's grey
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);
  ImageMeasurement expected;
  expected.lines = {ImageLine{102, 0}, ImageLine{141, 0}};  // u = 102 and u = 141: a little off
  hint.predicted = expected;
  hint.last_seen = expected;
  std::string description;
  nlohmann::json record;
  Detector without(I);
  EXPECT_THROW(without.findLimbs(hint, description, record), DetectionFailed);  // no pair, and no look to judge
  int asked = 0;
  hint.accept = [&](const TrackerSeed &) { return ++asked, true; };
  Detector detector(I);
  const TrackerSeed seed = detector.findLimbs(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 2u);
  EXPECT_EQ(asked, 1);
  EXPECT_NEAR(seed.lines[0][0].get_u(), 100, 1.5) << description;  // the limb found
  EXPECT_NEAR(seed.lines[1][0].get_u(), 139, 1.5) << description;  // the other: 39 px further, as expected
  EXPECT_EQ(record["other_limb"], "where the lost cylinder's width puts it");
  // The look refuses it: nothing.
  hint.accept = [](const TrackerSeed &) { return false; };
  Detector refused(I);
  EXPECT_THROW(refused.findLimbs(hint, description, record), DetectionFailed);
}

}  // namespace
}  // namespace primservo
