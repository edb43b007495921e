// Re-detection by appearance (issue 8, point 4): a line's edge template
// (app/track/LineProfiles.cpp, compareWithTemplate) tells the board's edge it
// followed from a bar's edge of the same contrast, which looks the same
// within a few pixels across it; the other contrast is refused, and a profile
// mostly out of the image cannot be judged. The detector skips a candidate
// its hint refuses and takes the next (app/track/AutoDetect.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "AutoDetect.h"
#include "LineProfiles.h"

namespace primservo {
namespace {

const vpCameraParameters kPixels(1, 1, 0, 0);  // normalised coordinates are pixels

/// Grey `light` over the columns [from, to) (area coverage at the ends), `dark` elsewhere.
void paintBand(vpImage<unsigned char> &I, double from, double to, int light, int dark) {
  for (unsigned j = 0; j < I.getWidth(); ++j) {
    const double covered = std::clamp(std::min(j + 0.5, to) - std::max(j - 0.5, from), 0.0, 1.0);
    for (unsigned i = 0; i < I.getHeight(); ++i)
      I[i][j] = static_cast<unsigned char>(std::lround(dark + (light - dark) * covered));
  }
}

std::vector<vpImagePoint> sitesOn(double u) {
  std::vector<vpImagePoint> sites;
  for (double v = 10; v <= 110; v += 5) {
    vpImagePoint p;
    p.set_uv(u, v);
    sites.push_back(p);
  }
  return sites;
}

ImageLine vertical(double u) { return ImageLine{u, 0.0}; }  // x = u: light on the left below

TEST(RedetectAppearance, TheBoardsEdgeMatchesABarsEdgeOfTheSameContrastDoesNot) {
  // The template: a board (200) on the left of u = 60, the background (95) on its right.
  vpImage<unsigned char> board(120, 160);
  paintBand(board, -1000, 60, 200, 95);
  const auto edge = learnEdgeTemplate(board, kPixels, vertical(60), sitesOn(60));
  ASSERT_TRUE(edge);
  // The same edge elsewhere: alike.
  vpImage<unsigned char> moved(120, 160);
  paintBand(moved, -1000, 83.4, 200, 95);
  const auto same = compareWithTemplate(moved, kPixels, vertical(83), sitesOn(83), *edge);
  ASSERT_TRUE(same);
  EXPECT_LT(same->mismatch, 0.1);
  EXPECT_NEAR(same->offset, 0.4, 0.1);
  // A bar 20 px wide (light from 63 to 83): its right edge has the board edge's contrast,
  // and the same profile within 20 px; over the template's width it is something else.
  vpImage<unsigned char> bar(120, 160);
  paintBand(bar, 63, 83, 200, 95);
  const auto other = compareWithTemplate(bar, kPixels, vertical(83), sitesOn(83), *edge);
  ASSERT_TRUE(other);
  EXPECT_GT(other->mismatch, 0.35);
  // Its left edge has the other contrast: nothing alike within reach.
  const auto flipped = compareWithTemplate(bar, kPixels, vertical(63), sitesOn(63), *edge);
  ASSERT_TRUE(flipped);
  EXPECT_TRUE(std::isinf(flipped->mismatch));
  // 3 px from the border: too little of the profile in view to judge.
  vpImage<unsigned char> border(120, 160);
  paintBand(border, -1000, 157, 200, 95);
  EXPECT_FALSE(compareWithTemplate(border, kPixels, vertical(157), sitesOn(157), *edge));
}

TEST(RedetectAppearance, TheDetectorSkipsACandidateItsHintRefusesAndTakesTheNext) {
  // Two vertical edges: a long one at u = 40 and a shorter one at u = 120.
  vpImage<unsigned char> I(160, 200, 60);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      if (j >= 40 && j < 80) I[i][j] = 200;
      if (j >= 120 && i >= 40 && i < 120) I[i][j] = 200;
    }
  std::string description;
  nlohmann::json record;
  {
    Detector detector(I);
    const TrackerSeed first = detector.findLine({}, description, record);
    ASSERT_EQ(first.lines.size(), 1u);
  }
  Detector detector(I);
  DetectionHint hint;
  int asked = 0;
  double refused_u = -1;
  hint.accept = [&](const TrackerSeed &candidate) {
    ++asked;
    if (asked > 1) return true;
    refused_u = candidate.lines[0][0].get_u();
    return false;  // the best candidate does not look like the lost line
  };
  const TrackerSeed seed = detector.findLine(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_GE(asked, 2);
  EXPECT_GT(std::fabs(seed.lines[0][0].get_u() - refused_u), 5.0) << description;
  EXPECT_EQ(record["refused_by_appearance"].get<int>(), 1);
  // Every candidate refused: a failure that says so.
  Detector none(I);
  hint.accept = [](const TrackerSeed &) { return false; };
  try {
    none.findLine(hint, description, record);
    FAIL() << "expected DetectionFailed";
  } catch (const DetectionFailed &e) {
    EXPECT_NE(std::string(e.what()).find("refused by their appearance"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace primservo
