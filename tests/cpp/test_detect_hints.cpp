// What points detection at the object (app/track/AutoDetect.cpp): a pixel a
// person picks (`init: {auto: true, near: ...}`) is near the edge's segment,
// not merely on the line through some other, distant edge (on
// ViSP-images/mbt-depth/castel a pixel on the tower took a window's edge
// 340 px away whose line passed by it); after a loss, a line turned further
// from the predicted one than the angle gate is another edge, however wide
// the distance gate has grown (on mbt/cube another side of the same box).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "AutoDetect.h"
#include "DetectedSegment.h"
#include "EdgeShapes.h"

namespace primservo {
namespace {

const auto segment = segmentBetween;

TEST(DetectHints, DistanceToASegmentIsToItsNearestPoint) {
  const DetectedLine l = segment(100, 50, 100, 150);
  EXPECT_NEAR(distanceToSegment(l, 110, 100), 10, 1e-9);  // beside it
  EXPECT_NEAR(distanceToSegment(l, 100, 190), 40, 1e-9);  // beyond an end, on its line
  EXPECT_NEAR(distanceToSegment(l, 103, 46), 5, 1e-9);    // off an end
}

TEST(DetectHints, ThePickedPixelTakesTheEdgeBesideItNotOneWhoseLinePassesBy) {
  // A dark block on the left whose right side (u = 120, rows 60-220) is 12 px
  // from the picked pixel; far to the right, a bright band's long horizontal
  // edge (v = 140, u 250-390) whose line runs through that pixel.
  vpImage<unsigned char> I(300, 400, 128);
  for (unsigned i = 60; i < 220; ++i)
    for (unsigned j = 20; j < 120; ++j) I[i][j] = 40;
  for (unsigned i = 140; i < 300; ++i)
    for (unsigned j = 250; j < 390; ++j) I[i][j] = 230;
  vpImagePoint picked;
  picked.set_uv(132, 140);
  DetectionHint hint;
  hint.near = {picked};
  Detector detector(I);
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findLine(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_NEAR(seed.lines[0][0].get_u(), 120, 2) << description;
  EXPECT_NEAR(seed.lines[0][1].get_u(), 120, 2) << description;
}

TEST(DetectHints, ALineTurnedPastTheAngleGateIsRefusedWhateverTheDistanceGate) {
  // The predicted line: vertical through (200, 150). In the frame, only an
  // edge through that point turned 70° (a dark band's side).
  vpImage<unsigned char> I(300, 400, 200);
  for (unsigned i = 0; i < 300; ++i)
    for (unsigned j = 0; j < 400; ++j)
      if ((j - 200.0) * std::cos(70 * M_PI / 180) - (i - 150.0) * std::sin(70 * M_PI / 180) < 0) I[i][j] = 60;
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);  // normalised coordinates are pixels
  ImageMeasurement predicted;
  predicted.lines = {ImageLine{200, 0}};  // u = 200
  hint.predicted = predicted;
  hint.gate_px = 80;  // a distance gate grown over lost frames: 70 (degrees as pixels) passes it
  std::string description;
  nlohmann::json record;
  Detector wide(I);
  EXPECT_NO_THROW(wide.findLine(hint, description, record)) << "the distance gate alone lets the turned edge in";
  hint.last_seen = predicted;
  hint.gate_deg = 20;
  Detector gated(I);
  EXPECT_THROW(gated.findLine(hint, description, record), DetectionFailed);
}

/// A grey image, darker on one side of the line through (u, v) turned `deg` from the vertical.
vpImage<unsigned char> halfPlane(double u, double v, double deg) {
  vpImage<unsigned char> I(300, 400, 200);
  const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j)
      if ((j - u) * c - (i - v) * s < 0) I[i][j] = 60;
  return I;
}

TEST(DetectHints, AnEdgeNearTheClickedPointsMayNotCrossTheLineTheyDraw) {
  // Init points that did not start the tracker (RecordedFrames.cpp) point
  // with their middle, (200, 150), and draw a vertical line: the one edge
  // there turned 60° crosses it (on a dull real frame, another edge 81° off
  // was taken); one turned 10° is the line clicked a few pixels off.
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);  // normalised coordinates are pixels
  vpImagePoint middle;
  middle.set_uv(200, 150);
  hint.near = {middle};
  ImageMeasurement clicked;
  clicked.lines = {ImageLine{200, 0}};  // u = 200
  std::string description;
  nlohmann::json record;
  Detector pointed_only(halfPlane(205, 150, 60));
  EXPECT_NO_THROW(pointed_only.findLine(hint, description, record)) << "the near pixel alone lets the crossing edge in";
  hint.last_seen = clicked;
  hint.gate_deg = 20;
  Detector crossing(halfPlane(205, 150, 60));
  EXPECT_THROW(crossing.findLine(hint, description, record), DetectionFailed);
  Detector along(halfPlane(205, 150, 10));
  const TrackerSeed seed = along.findLine(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_NEAR(0.5 * (seed.lines[0][0].get_u() + seed.lines[0][1].get_u()), 205, 3) << description;
}

TEST(DetectHints, LimbsNearTheClickedPointsMayNotCrossTheLimbsTheyDraw) {
  // Four init points draw two vertical limbs, u = 180 and 220; a bright bar
  // lying across them (rows 130-170) has the only pair of edges there.
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);
  vpImagePoint middle;
  middle.set_uv(200, 150);
  hint.near = {middle};
  auto bar = [](bool upright) {
    vpImage<unsigned char> I(300, 400, 90);
    for (unsigned i = 0; i < I.getHeight(); ++i)
      for (unsigned j = 0; j < I.getWidth(); ++j)
        if (upright ? (j >= 180 && j < 220 && i >= 60 && i < 240) : (i >= 130 && i < 170 && j >= 90 && j < 310))
          I[i][j] = 220;
    return I;
  };
  ImageMeasurement clicked;
  clicked.lines = {ImageLine{180, 0}, ImageLine{220, 0}};
  std::string description;
  nlohmann::json record;
  Detector pointed_only(bar(false));
  EXPECT_NO_THROW(pointed_only.findLimbs(hint, description, record)) << "the near pixel alone takes the bar";
  hint.last_seen = clicked;
  hint.gate_deg = 20;
  Detector across(bar(false));
  EXPECT_THROW(across.findLimbs(hint, description, record), DetectionFailed);
  Detector upright(bar(true));
  const TrackerSeed seed = upright.findLimbs(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 2u);
  EXPECT_NEAR(0.5 * (seed.lines[0][0].get_u() + seed.lines[1][0].get_u()), 200, 3) << description;
}

/// White discs of radius r at the centres, on a dark background (4 × 4 samples a pixel).
vpImage<unsigned char> discs(const std::vector<std::array<double, 2>> &centres, double r) {
  vpImage<unsigned char> I(240, 320, 40);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      int inside = 0;
      for (int s = 0; s < 4; ++s)
        for (int t = 0; t < 4; ++t)
          for (const auto &c : centres)
            inside += std::hypot(j + (t + 0.5) / 4 - 0.5 - c[0], i + (s + 0.5) / 4 - 0.5 - c[1]) <= r;
      I[i][j] = static_cast<unsigned char>(40 + (220 - 40) * std::min(inside, 16) / 16);
    }
  return I;
}

TEST(DetectHints, AWideGateAroundAnEllipseTakesItOnlyWhenItIsAlone) {
  // Last seen at (100, 120), 15 px across; the gate grown to 100 px. One disc
  // 60 px away is the one lost (a hand-held sphere the camera turned from);
  // two alike there (mire-2's dots) cannot be told apart: refused.
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);
  ImageMeasurement last;
  last.ellipse = ImageEllipse{100, 120, 15.0 * 15 / 4, 0, 15.0 * 15 / 4};  // xc, yc, n20, n11, n02 (pixels²)
  hint.predicted = last;
  hint.gate_px = 100;
  hint.unique = true;
  std::string description;
  nlohmann::json record;
  Detector alone(discs({{{160, 120}}}, 15));
  const TrackerSeed seed = alone.findEllipse(hint, description, record);
  EXPECT_NEAR(seed.ellipse_center.get_u(), 160, 1) << description;
  Detector pair(discs({{{160, 120}}, {{100, 180}}}, 15));
  EXPECT_THROW(pair.findEllipse(hint, description, record), DetectionFailed);
  hint.unique = false;  // the nearest of them, as after a loss within the usual gate
  Detector nearest(discs({{{160, 120}}, {{100, 180}}}, 15));
  EXPECT_NO_THROW(nearest.findEllipse(hint, description, record));
}

}  // namespace
}  // namespace primservo
