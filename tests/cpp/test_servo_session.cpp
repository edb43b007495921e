// The loop's state: a jump of the features that no motion explains is a
// tracking loss, and a (re)initialisation is not a jump.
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

}  // namespace

TEST(ServoSession, AnUnexplainedJumpIsATrackingLoss) {
  const Task task = sphereTask(3.0);
  ServoSession session(task);
  session.setMotionKnown(false);  // open loop: compared with the previous frame
  const vpHomogeneousMatrix before(0, 0, 0.5, 0, 0, 0), after(0.0035, 0, 0.5, 0, 0, 0);  // 5.6 px to the right
  const vpImage<unsigned char> I0 = render(task, before), I1 = render(task, after);
  session.initTrackers(I0, {seedFromGeometry(task.scene[0], before, task.camera.cam, 640, 480)});
  try {
    session.track(I1);
    FAIL() << "a 5.6 px jump with max_jump_px 3 must be a loss";
  } catch (const TrackingLost &lost) {
    EXPECT_NE(std::string(lost.what()).find("jumped"), std::string::npos) << lost.what();
  }
}

TEST(ServoSession, TheSameMotionUnderTheLimitIsTracked) {
  const Task task = sphereTask(10.0);
  ServoSession session(task);
  session.setMotionKnown(false);
  const vpHomogeneousMatrix before(0, 0, 0.5, 0, 0, 0), after(0.0035, 0, 0.5, 0, 0, 0);
  session.initTrackers(render(task, before), {seedFromGeometry(task.scene[0], before, task.camera.cam, 640, 480)});
  EXPECT_NO_THROW(session.track(render(task, after)));
  EXPECT_NEAR(session.s()[0], 0.0035 / 0.5, 0.3 / 800);  // the sphere centre moved to x = 7e-3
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
