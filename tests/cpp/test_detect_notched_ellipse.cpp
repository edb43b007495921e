// Automatic detection (app/track/EdgeShapes.cpp, findEllipses) of an ellipse
// part of whose contour is something else: ViSP-images/circle is a disc with
// a square notch (23 % of the contour), whose single fit was 8.6 px RMS off
// and refused. The contour is fitted again on its points nearest the last fit
// (trimmed least squares) and kept when most of it lies on the ellipse; a
// square, most of which does not, is still no ellipse.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <visp3/core/vpImage.h>

#include "AutoDetect.h"

namespace primservo {
namespace {

/// White (230) on black (20), 4 x 4 samples a pixel, where `inside(u, v)`.
template <typename Inside>
vpImage<unsigned char> drawn(Inside inside) {
  vpImage<unsigned char> I(160, 200, 20);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      int n = 0;
      for (int s = 0; s < 4; ++s)
        for (int t = 0; t < 4; ++t) n += inside(j + (t + 0.5) / 4 - 0.5, i + (s + 0.5) / 4 - 0.5);
      I[i][j] = static_cast<unsigned char>(20 + 210 * n / 16);
    }
  return I;
}

TEST(DetectNotchedEllipse, ADiscWithASquareNotchIsFoundWhereTheDiscIs) {
  const double uc = 95.3, vc = 80.6, r = 40;
  const auto I = drawn([&](double u, double v) {
    const bool disc = std::hypot(u - uc, v - vc) <= r;
    const bool notch = u > uc + 18 && u < uc + 45 && v > vc - 15 && v < vc + 12;
    return disc && !notch;
  });
  Detector detector(I);
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findEllipse({}, description, record);
  ASSERT_TRUE(seed.has_ellipse) << description;
  EXPECT_NEAR(seed.ellipse_center.get_u(), uc, 0.5) << description;
  EXPECT_NEAR(seed.ellipse_center.get_v(), vc, 0.5) << description;
  const auto axes = record["ellipse"]["semi_axes"];
  EXPECT_NEAR(axes[0].get<double>(), r, 1.0);
  EXPECT_NEAR(axes[1].get<double>(), r, 1.0);
}

TEST(DetectNotchedEllipse, ASquareIsNoEllipse) {
  const auto I = drawn([](double u, double v) { return std::fabs(u - 100) <= 25 && std::fabs(v - 80) <= 25; });
  Detector detector(I);
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findEllipse({}, description, record), DetectionFailed) << description;
}

}  // namespace
}  // namespace primservo
