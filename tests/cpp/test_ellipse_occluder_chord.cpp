// An occluder across a drawn ellipse whose side has the contour's polarity (a
// dark bar over a white disc on black: mire-2's disc in
// tests/python/test_footage_tracking.py) gives the sites that search the
// hidden arc a straight edge, a chord inside the contour. Those sites, on one
// line within half a pixel, are dropped before the fit when the ellipse
// fitted without them passes well away from their run
// (app/track/EllipseTracker.cpp, withoutStraightRun). Without that, with the
// bar over a quarter to a third of mire-2's disc the fit through the chord's
// sites went 7-8 px off, logged tracked, one frame in three, and the disc was
// lost; here the centre went 5.3 px off at a quarter, 7.6 px at a third.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(600, 600, 160, 120);
constexpr double kRadius = 25;

/// A white disc (220) of radius kRadius centred at (uc, 120) on black (30), a
/// dark bar (45) over its right side covering `cover` of its width (0: none),
/// 4 x 4 supersampled.
vpImage<unsigned char> discUnderBar(double uc, double cover) {
  vpImage<unsigned char> I(240, 320);
  const double vc = 120, bar_left = uc + kRadius * (1 - 2 * cover);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      double sum = 0;
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q) {
          const double u = j + (q + 0.5) / 4 - 0.5, v = i + (p + 0.5) / 4 - 0.5;
          const bool bar = cover > 0 && u >= bar_left && u <= bar_left + 80 && std::fabs(v - vc) <= 0.7 * kRadius;
          const bool disc = std::hypot(u - uc, v - vc) <= kRadius;
          sum += bar ? 45 : disc ? 220 : 30;
        }
      I[i][j] = static_cast<unsigned char>(std::lround(sum / 16));
    }
  return I;
}

TrackerSeed seedOn(double uc) {
  TrackerSeed seed;
  for (int k = 0; k < 8; ++k) {
    const double t = k * M_PI / 4;
    seed.ellipse_points.emplace_back(120 + kRadius * std::sin(t), uc + kRadius * std::cos(t));  // (i, j)
  }
  return seed;
}

TEST(EllipseOccluderChord, ADiscUnderABarOverAThirdOfItsWidthStaysOnTheDisc) {
  auto tracker = makeEllipseTracker(TrackerSpec{}, kCamera);
  ASSERT_NO_THROW(tracker->init(discUnderBar(150, 0), seedOn(150)));
  // The disc drifts 0.5 px a frame; the bar slides in from its right side to
  // a third of its width over 24 frames and stays there.
  TrackGuide guide;
  guide.range = 24;  // the default tracker.range: the chord lies within reach of the hidden arc's sites
  guide.retry_range = 48;
  for (int k = 1; k <= 32; ++k) {
    const double uc = 150 + 0.5 * k, cover = std::min(k, 24) / 24.0 * 0.34;
    ASSERT_NO_THROW(tracker->track(discUnderBar(uc, cover), guide)) << "frame " << k;
    const auto e = *tracker->measurement().ellipse;
    EXPECT_NEAR(kCamera.get_u0() + e.xc * kCamera.get_px(), uc, 0.5) << "frame " << k << ", cover " << cover;
    EXPECT_NEAR(kCamera.get_v0() + e.yc * kCamera.get_py(), 120, 0.5) << "frame " << k << ", cover " << cover;
  }
}

TEST(EllipseOccluderChord, ADiscWithNoBarKeepsAllItsEdges) {
  // No straight run on a whole disc: tracked as before, within 0.2 px.
  auto tracker = makeEllipseTracker(TrackerSpec{}, kCamera);
  ASSERT_NO_THROW(tracker->init(discUnderBar(150, 0), seedOn(150)));
  for (int k = 1; k <= 10; ++k) {
    ASSERT_NO_THROW(tracker->track(discUnderBar(150 + k, 0), TrackGuide{})) << "frame " << k;
    const auto e = *tracker->measurement().ellipse;
    EXPECT_NEAR(kCamera.get_u0() + e.xc * kCamera.get_px(), 150 + k, 0.2) << "frame " << k;
  }
}

}  // namespace
}  // namespace primservo
