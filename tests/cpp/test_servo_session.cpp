// The loop's state: each primitive's motion is predicted, a measurement far
// from the prediction is refused (a jump no motion explains), fast predicted
// motion is tracked, and a (re)initialisation is not a jump.
#include <gtest/gtest.h>

#include "Renderer.h"
#include "ServoSession.h"
#include "Task.h"

using namespace primservo;

namespace {

Task sphereTask(double max_jump_px) {
  return parseTask("camera: {px: 800, py: 800, u0: 320, v0: 240}\n"
                   "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.03}\n"
                   "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\n"
                   "tracker: {max_jump_px: " + std::to_string(max_jump_px) + "}\n",
                   "inline", ".");
}

vpImage<unsigned char> render(const Task &task, const vpHomogeneousMatrix &cMo) {
  Renderer renderer(task.scene, task.camera.cam, task.camera.width, task.camera.height, {});
  vpImage<unsigned char> I;
  renderer.render(cMo, I);
  return I;
}

/// The sphere's pose x_px pixels right of the optical axis (800 px focal, 0.5 m away).
vpHomogeneousMatrix sphereAt(double x_px) { return vpHomogeneousMatrix(x_px * 0.5 / 800, 0, 0.5, 0, 0, 0); }

/// Open loop: the sphere found at x = 0, then tracked moving `step_px` a frame to the right.
void followRightwards(ServoSession &session, const Task &task, int frames, double step_px) {
  session.setMotionKnown(false);  // open loop: predicted from the image's own motion
  session.initTrackers(render(task, sphereAt(0)), {seedFromGeometry(task.scene[0], sphereAt(0), task.camera.cam, 640, 480)});
  for (int k = 1; k <= frames; ++k) ASSERT_NO_THROW(session.track(render(task, sphereAt(step_px * k)))) << "frame " << k;
}

}  // namespace

TEST(ServoSession, AJumpAwayFromThePredictionIsRefused) {
  // The sphere (48 px in radius) moves 4 px a frame to the right; the filter
  // learns it. Then it is 56 px back to the left, more than its radius: no
  // motion explains that (another object). Within its radius an ellipse's
  // centre passes (test_primitive_motion_gate.cpp).
  const Task task = sphereTask(3.0);
  ServoSession session(task);
  followRightwards(session, task, 8, 4);
  EXPECT_NEAR(session.predicted(0)->ellipse->xc * 800, 36, 1.0);  // the next frame expected 4 px further
  try {
    session.track(render(task, sphereAt(-20)));
    FAIL() << "a 56 px jump against the predicted motion must be refused";
  } catch (const TrackingLost &lost) {
    EXPECT_NE(std::string(lost.what()).find("from its prediction"), std::string::npos) << lost.what();
  }
}

TEST(ServoSession, FastSteadyMotionIsTrackedWithTheDefaultRange) {
  // 20 px a frame, twice the configured search range: the prediction puts the
  // moving edges where the sphere will be, and no frame is lost.
  const Task task = sphereTask(10.0);
  ServoSession session(task);
  session.setMotionKnown(false);
  auto at = [](double x) { return vpHomogeneousMatrix(x, 0, 0.5, 0, 0, 0); };
  const double px_to_m = 0.5 / 800;
  session.initTrackers(render(task, at(-150 * px_to_m)),
                       {seedFromGeometry(task.scene[0], at(-150 * px_to_m), task.camera.cam, 640, 480)});
  for (int k = 1; k <= 14; ++k) {
    const double x = (-150 + 20 * k) * px_to_m;
    ASSERT_NO_THROW(session.track(render(task, at(x)))) << "frame " << k;
    EXPECT_NEAR(session.s()[0], session.groundTruth(at(x))[0], 0.3 / 800) << "frame " << k;
  }
  EXPECT_NEAR(session.predicted(0)->ellipse->xc * 800, 130 + 20, 3.0);  // the next frame, 20 px on
}

TEST(ServoSession, ReinitialisationIsNotAJump) {
  const Task task = sphereTask(3.0);
  ServoSession session(task);
  session.setMotionKnown(false);
  const vpHomogeneousMatrix before(0, 0, 0.5, 0, 0, 0), far(0.02, 0, 0.5, 0, 0, 0);  // 32 px away
  session.initTrackers(render(task, before), {seedFromGeometry(task.scene[0], before, task.camera.cam, 640, 480)});
  const vpImage<unsigned char> I = render(task, far);
  session.reinitTracker(0, I, seedFromGeometry(task.scene[0], far, task.camera.cam, 640, 480));
  EXPECT_NO_THROW(session.updateFeatures());
  EXPECT_NEAR(session.s()[0], 0.02 / 0.5, 0.3 / 800);
}

TEST(ServoSession, ReDetectionStartsTheMotionAgain) {
  // Moving 4 px a frame, lost for three frames (the prediction coasts on),
  // then re-detected 30 px from where the prediction went: that jump is not
  // motion. The next frame is expected where it was re-detected, not
  // further along a rate made of the jump (on ViSP-images/mbt/cube such a
  // rate turned a lost edge 5° a frame, and the next re-detection took
  // another side of the box).
  const Task task = sphereTask(3.0);
  ServoSession session(task);
  followRightwards(session, task, 8, 4);
  for (int k = 0; k < 3; ++k) session.coast();  // predicted on to 32 + 12 = 44 px
  const double found_px = 74;
  const vpImage<unsigned char> I = render(task, sphereAt(found_px));
  session.reinitTracker(0, I, seedFromGeometry(task.scene[0], sphereAt(found_px), task.camera.cam, 640, 480));
  session.updateFeatures();
  ASSERT_TRUE(session.predicted(0));
  EXPECT_NEAR(session.predicted(0)->ellipse->xc * 800, found_px, 1.0);
}
