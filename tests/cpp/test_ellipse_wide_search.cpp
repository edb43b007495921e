// The first search after a start is as wide as an unknown motion needs (the
// motion filter's first guide, up to tracker.max_range): around a small
// ellipse it reaches the next contour. On ViSP-images/mbt-depth/castel at
// `--step 2` the tower's 12 px port took its plate's edges, the gate refused
// the fit and the frame was lost (tests/python/test_footage_tracking.py).
// When the gate would refuse a wide search's fit, the ellipse tracker now
// searches the configured range around the prediction again, and keeps that
// fit only when it holds more of the contour, closer, and the gate takes it
// (app/track/EllipseTracker.cpp, narrowFitHolds). That it does not keep a fit
// of the background is tested on a hand-held sphere where it did
// (tests/python/test_footage_tracking.py).

#include <gtest/gtest.h>

#include <cmath>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include "PrimitiveMotion.h"
#include "Task.h"
#include "TrackerParts.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(600, 600, 160, 120);
constexpr double kRadiusPx = 12;

/// A port: a light disc (grey 130, radius 12 px) at (uc, vc) in a darker ring
/// (70, out to 15 px) on a square plate (120, 56 px wide) on a dark wall (40),
/// 4 x 4 supersampled. The plate's edges lie 16-28 px outside the disc's, with
/// the disc's contrast and sign.
vpImage<unsigned char> port(double uc, double vc) {
  vpImage<unsigned char> I(240, 320);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      double sum = 0;
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q) {
          const double du = j + (q + 0.5) / 4 - 0.5 - uc, dv = i + (p + 0.5) / 4 - 0.5 - vc;
          const double r = std::hypot(du, dv);
          sum += r <= kRadiusPx ? 130 : r <= 15 ? 70 : std::max(std::fabs(du), std::fabs(dv)) <= 28 ? 120 : 40;
        }
      I[i][j] = static_cast<unsigned char>(std::lround(sum / 16));
    }
  return I;
}

TrackerSeed seedAt(double uc, double vc) {
  TrackerSeed seed;
  seed.has_ellipse = true;
  seed.ellipse_center.set_uv(uc, vc);
  seed.n20 = seed.n02 = kRadiusPx * kRadiusPx / 4;  // a circle's n20 = r² / 4
  return seed;
}

double centreU(const ImageMeasurement &m) { return kCamera.get_u0() + m.ellipse->xc * kCamera.get_px(); }
double centreV(const ImageMeasurement &m) { return kCamera.get_v0() + m.ellipse->yc * kCamera.get_py(); }

TEST(EllipseWideSearch, TheFirstSearchAfterAStartDoesNotLoseASmallEllipseToTheNextContour) {
  const TrackerSpec settings;
  auto tracker = makeEllipseTracker(settings, kCamera);
  tracker->init(port(150, 110), seedAt(150, 110));
  ASSERT_NEAR(centreU(tracker->measurement()), 150, 0.5);
  PrimitiveMotion motion(settings, kCamera, 0.04, /*camera_motion_known=*/false);
  motion.restart(tracker->measurement());
  const TrackGuide guide = motion.guide();
  ASSERT_GT(guide.range, static_cast<unsigned>(settings.range)) << "the first guide searches wider than the range";
  ASSERT_TRUE(guide.accepts);
  // The port moves 3 px: the wide search reaches the plate's edges.
  const auto next = port(153, 111);
  ASSERT_NO_THROW(tracker->track(next, guide));
  const ImageMeasurement m = tracker->measurement();
  EXPECT_NO_THROW(motion.gate(m, "port")) << "the fit is refused as another object";
  EXPECT_NEAR(centreU(m), 153, 0.5);
  EXPECT_NEAR(centreV(m), 111, 0.5);
}

}  // namespace
}  // namespace primservo
