// Automatic detection (app/track/AutoDetect.cpp, EdgeShapes.cpp) of a small
// ellipse: a white dot 12 × 8 px on a dark board, as mire-2's dots are when
// the box tilts; re-detection after a loss has to find it. It was refused for
// a semi-axis under 5 px.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <visp3/core/vpImage.h>

#include "AutoDetect.h"

namespace primservo {
namespace {

vpImage<unsigned char> smallDot(double uc, double vc, double a, double b) {
  vpImage<unsigned char> I(120, 160, 40);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      int inside = 0;
      for (int s = 0; s < 4; ++s)
        for (int t = 0; t < 4; ++t) {
          const double u = j + (t + 0.5) / 4 - 0.5 - uc, v = i + (s + 0.5) / 4 - 0.5 - vc;
          inside += (u * u) / (a * a) + (v * v) / (b * b) <= 1;
        }
      I[i][j] = static_cast<unsigned char>(40 + (220 - 40) * inside / 16);
    }
  return I;
}

TEST(DetectSmallEllipse, ADotWithASemiAxisOfFourPixelsIsFound) {
  const vpImage<unsigned char> I = smallDot(70.3, 55.6, 6, 4);
  Detector detector(I);
  DetectionHint hint;
  hint.roi = std::array<double, 4>{50, 40, 90, 70};
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findEllipse(hint, description, record);
  ASSERT_TRUE(seed.has_ellipse) << description;
  EXPECT_NEAR(seed.ellipse_center.get_u(), 70.3, 0.5);
  EXPECT_NEAR(seed.ellipse_center.get_v(), 55.6, 0.5);
  const auto axes = record["ellipse"]["semi_axes"];
  EXPECT_NEAR(axes[0].get<double>(), 6, 1.0);
  EXPECT_NEAR(axes[1].get<double>(), 4, 1.0);
}

TEST(DetectSmallEllipse, NotASpeckOfTwoPixels) {
  const vpImage<unsigned char> I = smallDot(70, 55, 2, 2);
  Detector detector(I);
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findEllipse({}, description, record), DetectionFailed);
}

}  // namespace
}  // namespace primservo
