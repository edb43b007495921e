// An ellipse a little larger than a dot (semi-axes 12-16 px) is tracked site by
// site, as dots are (app/track/EllipseTracker.cpp, kSmallEllipsePx): on the
// round port of ViSP-images/mbt-depth/castel's tower (13 x 12 px) vpMeEllipse
// (3.5.0) failed again and again ("The points do not belong to an ellipse!")
// and lost 9 of its 30 frames (tests/python/test_footage_tracking.py). This
// synthetic port, without the real one's blur and light, is tracked either
// way: here the site-by-site path is held to the accuracy of dots, 0.5 px.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include "AutoDetect.h"
#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(600, 600, 160, 120);

/// A light disc (grey 150) of semi-axes a, b (turned by `angle` rad) centred at
/// (uc, vc) on a darker plate (70) with a fine vertical grain, 4 x 4 supersampled.
vpImage<unsigned char> port(double uc, double vc, double a, double b, double angle) {
  vpImage<unsigned char> I(240, 320);
  const double c = std::cos(angle), s = std::sin(angle);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      int inside = 0;
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q) {
          const double du = j + (q + 0.5) / 4 - 0.5 - uc, dv = i + (p + 0.5) / 4 - 0.5 - vc;
          const double x = c * du + s * dv, y = -s * du + c * dv;
          inside += (x * x) / (a * a) + (y * y) / (b * b) <= 1;
        }
      const double grain = 6 * std::sin(0.9 * j) * std::sin(0.37 * i + 0.2 * j);
      I[i][j] = static_cast<unsigned char>(std::lround(70 + grain + (150 - 70) * inside / 16.0));
    }
  return I;
}

TEST(EllipseMidSize, APortOfSixteenByTwelvePixelsIsTrackedOnEveryFrame) {
  // Found by detection, as `init: {auto: true, near}` finds the castle's port.
  const auto first = port(150, 110, 16, 12.5, 0.5);
  Detector detector(first);
  DetectionHint hint;
  hint.roi = std::array<double, 4>{120, 85, 180, 135};
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findEllipse(hint, description, record);
  ASSERT_TRUE(seed.has_ellipse) << description;
  auto tracker = makeEllipseTracker(TrackerSpec{}, kCamera);
  tracker->init(first, seed);
  // It drifts 1.5 px a frame to the right and grows and turns a little, as the camera moves round it.
  for (int k = 1; k <= 30; ++k) {
    const double uc = 150 + 1.5 * k, a = 16 - 0.1 * k, b = 12.5 + 0.05 * k;
    ASSERT_NO_THROW(tracker->track(port(uc, 110, a, b, 0.5 + 0.01 * k), TrackGuide{})) << "frame " << k;
    const auto e = *tracker->measurement().ellipse;
    EXPECT_NEAR(kCamera.get_u0() + e.xc * kCamera.get_px(), uc, 0.5) << "frame " << k;
    EXPECT_NEAR(kCamera.get_v0() + e.yc * kCamera.get_py(), 110, 0.5) << "frame " << k;
  }
}

}  // namespace
}  // namespace primservo
