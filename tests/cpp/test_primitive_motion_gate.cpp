// The innovation gate of app/track/PrimitiveMotion.cpp on an ellipse's
// moments: a size may halve or double from one frame to the next (after one
// blurred frame the filter carries its shape change on, and the true shape
// of the next frame must not be refused); beyond that, or with the centre
// far off, the measurement is another object. A centre may move up to the
// ellipse's smaller semi-axis whatever the filter's uncertainty. And the gate
// around where a line was (acceptsAroundLast), what a refused look-alike must
// pass to be taken for a prediction that overshot; and whether the rate is
// known yet after a restart, with how far a measurement moved from the last.

#include <gtest/gtest.h>

#include <string>

#include <visp3/core/vpCameraParameters.h>

#include "PrimitiveMotion.h"
#include "Task.h"
#include "Tracking.h"

namespace primservo {
namespace {

const vpCameraParameters kCamera(480, 480, 192, 144);

ImageMeasurement circle(double xc, double yc, double radius_px) {
  const double n = std::pow(radius_px / kCamera.get_px(), 2) / 4;  // n20 = n02 = r² / 4
  return {{}, ImageEllipse{xc, yc, n, 0, n}, {}};
}

/// A motion model that has seen a still circle (radius 24 px) for five frames.
PrimitiveMotion stillCircle() {
  PrimitiveMotion motion(TrackerSpec{}, kCamera, 0.04, false);
  motion.restart(circle(0.3, 0, 24));
  for (int k = 0; k < 4; ++k) motion.update(circle(0.3, 0, 24));
  return motion;
}

ImageMeasurement scaled(double n20_factor, double n02_factor, double du_px = 0) {
  ImageMeasurement m = circle(0.3 + du_px / kCamera.get_px(), 0, 24);
  m.ellipse->n20 *= n20_factor;
  m.ellipse->n02 *= n02_factor;
  return m;
}

TEST(PrimitiveMotionGate, AMomentMayHalveOrDouble) {
  const PrimitiveMotion motion = stillCircle();
  EXPECT_NO_THROW(motion.gate(scaled(1, 1), "tracker"));
  EXPECT_NO_THROW(motion.gate(scaled(1.7, 1), "tracker"));  // was refused at 1.5 times the prediction
  EXPECT_NO_THROW(motion.gate(scaled(1, 1.9), "tracker"));
  EXPECT_NO_THROW(motion.gate(scaled(0.55, 1), "tracker"));
}

TEST(PrimitiveMotionGate, MoreThanThatOrACentreFarOffIsAnotherObject) {
  const PrimitiveMotion motion = stillCircle();
  EXPECT_THROW(motion.gate(scaled(2.5, 1), "tracker"), TrackingLost);
  EXPECT_THROW(motion.gate(scaled(1, 0.4), "tracker"), TrackingLost);
  EXPECT_THROW(motion.gate(scaled(1, 1, 40), "tracker"), TrackingLost);
  try {
    motion.gate(scaled(2.5, 1), "tracker");
  } catch (const TrackingLost &lost) {
    EXPECT_NE(std::string(lost.what()).find("n20"), std::string::npos) << lost.what();
  }
}

TEST(PrimitiveMotionGate, ASizeNearTheLastFramesPassesWhenTheFilterLearnedARate) {
  // A small dot whose measured size fell 35 → 31 → 21 → 13 px² as a motion blur faded
  // (mire-2, frames 1-4): the filter extrapolates the fall, and the dot's true 12.4 px²
  // of the next frame is more than a factor of two from that prediction.
  PrimitiveMotion motion(TrackerSpec{}, kCamera, 0.04, false);
  auto dot = [](double n_px2) {
    const double n = n_px2 / (kCamera.get_px() * kCamera.get_px());
    return ImageMeasurement{{}, ImageEllipse{-0.16, 0.2, 22.0 / (480.0 * 480.0), 0, n}, {}};
  };
  motion.restart(dot(35));
  for (double n : {31.0, 21.0, 13.0}) motion.update(dot(n));
  const double predicted = motion.predicted()->ellipse->n02 * kCamera.get_px() * kCamera.get_px();
  ASSERT_LT(predicted, 12.4 / 2) << "the premise: the filter predicts the fall going on";
  EXPECT_NO_THROW(motion.gate(dot(12.4), "tracker"));
  EXPECT_THROW(motion.gate(dot(40), "tracker"), TrackingLost);  // far from both
}

/// An ellipse of semi-axes a (along u) and b (along v) pixels centred at (xc, yc).
ImageMeasurement ellipse(double xc, double yc, double a_px, double b_px) {
  const double px2 = kCamera.get_px() * kCamera.get_px();
  return {{}, ImageEllipse{xc, yc, a_px * a_px / 4 / px2, 0, b_px * b_px / 4 / px2}, {}};
}

TEST(PrimitiveMotionGate, ALargeEllipsesCentreMayMoveUpToItsSmallerSemiAxis) {
  // ViSP-images/ellipse-1 at --step 3: a 90 x 195 px ellipse 43 px from its
  // prediction, whose uncertainty allowed 38 px, was the ellipse.
  PrimitiveMotion motion(TrackerSpec{}, kCamera, 0.04, false);
  motion.restart(ellipse(0.1, 0, 90, 195));
  for (int k = 0; k < 4; ++k) motion.update(ellipse(0.1, 0, 90, 195));
  const double sigma_gate_px = TrackerSpec{}.gate_sigma * motion.positionSigmaPx();
  ASSERT_LT(sigma_gate_px, 43) << "the premise: the filter's gate alone refuses 43 px";
  EXPECT_NO_THROW(motion.gate(ellipse(0.1 + 43 / kCamera.get_px(), 0, 90, 195), "tracker"));
  EXPECT_NO_THROW(motion.gate(ellipse(0.1, 85 / kCamera.get_px(), 90, 195), "tracker"));
  // Beyond its smaller semi-axis (90 px) and the filter's gate: refused, in any direction.
  EXPECT_THROW(motion.gate(ellipse(0.1 + 100 / kCamera.get_px(), 0, 90, 195), "tracker"), TrackingLost);
  EXPECT_THROW(motion.gate(ellipse(0.1, 100 / kCamera.get_px(), 90, 195), "tracker"), TrackingLost);
}

TEST(PrimitiveMotionGate, ASmallEllipseKeepsTheFiltersCentreGate) {
  const PrimitiveMotion motion = stillCircle();  // radius 24 px, the same filter as above
  ASSERT_LT(TrackerSpec{}.gate_sigma * motion.positionSigmaPx(), 43);
  EXPECT_THROW(motion.gate(scaled(1, 1, 43), "tracker"), TrackingLost);
}

/// A line moving 20 px a frame to the right (ρ grows), seen for six frames.
PrimitiveMotion movingLine() {
  PrimitiveMotion motion(TrackerSpec{}, kCamera, 0.04, false);
  auto line = [](int k) { return ImageMeasurement{{ImageLine{(20.0 * k) / kCamera.get_px(), 0.0}}, {}, {}}; };
  motion.restart(line(0));
  for (int k = 1; k < 6; ++k) motion.update(line(k));
  return motion;
}

ImageMeasurement lineAt(double rho_px, double theta_deg) {
  return {{ImageLine{rho_px / kCamera.get_px(), theta_deg * M_PI / 180}}, {}, {}};
}

TEST(PrimitiveMotionGate, WhereTheLineWasIsWhatAnOvershootLeaves) {
  // Last seen at ρ = 100 px, predicted at 120 px. The camera stopped: the
  // line is still at 100 px, or turned back: at 70 px, refused by the gate
  // around the prediction but where the line was.
  const PrimitiveMotion motion = movingLine();
  EXPECT_TRUE(motion.acceptsAroundLast(lineAt(100, 0)));
  EXPECT_THROW(motion.gate(lineAt(70, 0), "tracker"), TrackingLost);  // 50 px from the prediction, gate 38 px
  EXPECT_TRUE(motion.acceptsAroundLast(lineAt(70, 0)));
  // An occluder's side crossing the line: turned 32° from where the line was
  // (ServoSession::track forgave that for its look alone), or far from it.
  EXPECT_FALSE(motion.acceptsAroundLast(lineAt(100, 32)));
  EXPECT_FALSE(motion.acceptsAroundLast(lineAt(-100, 0)));
}

TEST(PrimitiveMotionGate, TheRateIsUnknownOnlyUntilTheFirstFrameAfterARestart) {
  // ServoSession::track judges the look of a line that jumps in that first
  // frame, where the gate, with no rate, lets any hand-held motion in.
  PrimitiveMotion motion(TrackerSpec{}, kCamera, 0.04, false);
  motion.restart(lineAt(100, 10));
  EXPECT_TRUE(motion.rateUnknown());
  EXPECT_NEAR(motion.movedPx(lineAt(112, 10)), 12, 1e-9);
  EXPECT_NEAR(motion.movedPx(lineAt(-88, 190)), 12, 1e-9);  // the same line the other way round
  motion.update(lineAt(112, 10));
  EXPECT_FALSE(motion.rateUnknown());
  EXPECT_NEAR(motion.movedPx(lineAt(112, 10)), 0, 1e-9);
  motion.restart(lineAt(50, 0));
  EXPECT_TRUE(motion.rateUnknown());
}

}  // namespace
}  // namespace primservo
