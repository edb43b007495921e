// The task function (paper eq. 9–13) against vpServo, the trajectory-tracking
// cost (eq. 19–21) at e = 0, and a user-chosen W (eq. 10).
#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <visp3/core/vpCylinder.h>
#include <visp3/visual_features/vpFeatureLine.h>

#include "visp_ext/CylinderFeatures.h"
#include "visp_ext/TaskFunction.h"
#include "visp_ext/TrajectoryTracking.h"

using namespace primservo;

namespace {

/// Four points of a square of side 0.2 m at z = 0 in the object frame,
/// projected at cMo and at cdMo into current and desired point features.
struct FourPoints {
  vpPoint points[4] = {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0),
                       vpPoint(-0.1, 0.1, 0)};
  vpFeaturePoint s[4], s_d[4];
  FourPoints(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo) {
    for (int i = 0; i < 4; ++i) {
      vpPoint p = points[i];
      p.track(cdMo);
      vpFeatureBuilder::create(s_d[i], p);
      s_d[i].set_Z(p.get_Z());
      p.track(cMo);
      vpFeatureBuilder::create(s[i], p);
      s[i].set_Z(p.get_Z());
    }
  }
  template <class Servo> void addTo(Servo &servo) {
    for (int i = 0; i < 4; ++i) servo.addFeature(s[i], s_d[i]);
  }
};

/// A single point: two features, four free d.o.f.
struct OnePoint {
  vpPoint point{0.02, -0.01, 0};
  vpFeaturePoint s, s_d;
  OnePoint(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo) {
    vpPoint p = point;
    p.track(cdMo);
    vpFeatureBuilder::create(s_d, p);
    s_d.set_Z(p.get_Z());
    p.track(cMo);
    vpFeatureBuilder::create(s, p);
    s.set_Z(p.get_Z());
  }
};

const vpHomogeneousMatrix cdMo(0, 0, 0.8, 0, 0, 0);
const vpHomogeneousMatrix cMo(0.05, -0.03, 1.1, vpMath::rad(8), vpMath::rad(-12), vpMath::rad(20));

vpColVector visp_velocity(vpServo::vpServoIteractionMatrixType type, double lambda) {
  FourPoints f(cMo, cdMo);
  vpServo servo;
  servo.setServo(vpServo::EYEINHAND_CAMERA);
  servo.setInteractionMatrixType(type, vpServo::PSEUDO_INVERSE);
  servo.setLambda(lambda);
  f.addTo(servo);
  return servo.computeControlLaw();
}

vpColVector our_velocity(InteractionMode mode, double lambda) {
  FourPoints f(cMo, cdMo);
  TaskFunction task;
  task.setInteractionMode(mode);
  task.setLambda(lambda);
  f.addTo(task);
  return task.computeControlLaw();
}

}  // namespace

TEST(TaskFunction, MatchesVpServoWithoutSecondaryCost) {
  const std::pair<vpServo::vpServoIteractionMatrixType, InteractionMode> modes[] = {
      {vpServo::DESIRED, InteractionMode::Desired},
      {vpServo::CURRENT, InteractionMode::Current},
      {vpServo::MEAN, InteractionMode::Mean}};
  for (const auto &[visp_mode, our_mode] : modes) {
    const vpColVector expected = visp_velocity(visp_mode, 0.7);
    const vpColVector got = our_velocity(our_mode, 0.7);
    ASSERT_GT(expected.frobeniusNorm(), 1e-3);  // a real motion is compared
    for (unsigned int i = 0; i < 6; ++i) EXPECT_NEAR(got[i], expected[i], 1e-10) << "component " << i;
  }
}

TEST(TaskFunction, AdaptiveGainMatchesVpServoWithTheSameGain) {
  // λ(‖e‖∞) of vpAdaptiveGain, as vpServo applies it: low far from convergence.
  const vpAdaptiveGain gain(4.0, 0.4, 30.0);
  FourPoints f(cMo, cdMo);
  vpServo servo;
  servo.setServo(vpServo::EYEINHAND_CAMERA);
  servo.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
  servo.setLambda(gain);
  f.addTo(servo);
  const vpColVector expected = servo.computeControlLaw();
  FourPoints g(cMo, cdMo);
  TaskFunction task;
  task.setAdaptiveGain(gain);
  g.addTo(task);
  const vpColVector got = task.computeControlLaw();
  for (unsigned int i = 0; i < 6; ++i) EXPECT_NEAR(got[i], expected[i], 1e-10) << "component " << i;
  // Far from s_d the gain is near λ(∞), well below λ(0).
  EXPECT_LT(task.gainAt(task.error()), 0.5 * 4.0);
  EXPECT_GT(task.gainAt(task.error()), 0.4);
  EXPECT_NEAR(task.gainAt(vpColVector(2, 0.0)), 4.0, 1e-12);
}

TEST(TaskFunction, DefaultWGivesE1EqualToFeatureError) {
  // W = L at s_d of full row rank: e1 = L L⁺ (s − s_d) = s − s_d (paper §4).
  const vpHomogeneousMatrix cMo_near(0.01, 0.0, 0.85, 0.02, 0.0, 0.0);
  OnePoint f(cMo_near, cdMo);
  TaskFunction task;
  task.addFeature(f.s, f.s_d);
  task.computeControlLaw();
  ASSERT_EQ(task.rank(), 2u);
  for (unsigned int i = 0; i < 2; ++i) EXPECT_NEAR(task.e1()[i], task.error()[i], 1e-12);
}

TEST(TaskFunction, UserWWithSameKernelGivesSameVelocityAndItsOwnE1) {
  OnePoint f(vpHomogeneousMatrix(0.01, 0.02, 0.9, 0.03, -0.02, 0.1), cdMo);
  TaskFunction reference;
  reference.addFeature(f.s, f.s_d);
  const vpColVector v_reference = reference.computeControlLaw();

  // W = M L with M invertible has the kernel of L (eq. 10).
  vpMatrix M(2, 2);
  M[0][0] = 2; M[0][1] = 1; M[1][0] = -0.5; M[1][1] = 3;
  const vpMatrix W = M * reference.desiredInteractionMatrix();
  TaskFunction task;
  task.addFeature(f.s, f.s_d);
  task.setW(W);
  EXPECT_NO_THROW(task.validateW());
  const vpColVector v = task.computeControlLaw();
  for (unsigned int i = 0; i < 6; ++i) EXPECT_NEAR(v[i], v_reference[i], 1e-10);
  const vpColVector e1_expected = W * (reference.desiredInteractionMatrix().pseudoInverse() * task.error());
  for (unsigned int i = 0; i < 2; ++i) EXPECT_NEAR(task.e1()[i], e1_expected[i], 1e-12);
}

TEST(TaskFunction, RejectsWWithAnotherKernelOrRank) {
  OnePoint f(cdMo, cdMo);
  TaskFunction task;
  task.addFeature(f.s, f.s_d);
  vpMatrix W(2, 6, 0.0);
  W[0][0] = 1; W[1][1] = 1;  // constrains vx, vy: not Ker L of a point
  task.setW(W);
  EXPECT_THROW(task.validateW(), std::invalid_argument);
  vpMatrix W_rank1(2, 6, 0.0);
  W_rank1[0][0] = 1; W_rank1[1][0] = 2;
  task.setW(W_rank1);
  EXPECT_THROW(task.validateW(), std::invalid_argument);
}

TEST(TrajectoryTracking, FreeMotionEqualsCommandedSpeedAtZeroErrorAndKeepsFeaturesStill) {
  // One point at s = s_d: the camera may translate along the ray and turn about
  // the point. Ask for vx = 5 cm/s, which the task can only realise partly.
  OnePoint f(cdMo, cdMo);
  TaskFunction task;
  task.addFeature(f.s, f.s_d);
  task.setLambda(0.5);
  TrajectorySchedule schedule({{cameraAxisIndex("vx"), 0.05, 0, 100}});
  schedule.setWeights(task.freeMotionProjector());
  const SecondaryTerms terms = schedule.terms(0, 0.04);  // x(t) − x0 − V t = 0 at the start
  const vpColVector v = task.computeControlLaw(&terms);
  EXPECT_NEAR(v[0], 0.05, 1e-12);
  // ṡ = L T_c = 0: the secondary motion is invisible in the image.
  const vpColVector s_dot = task.desiredInteractionMatrix() * v;
  EXPECT_LT(s_dot.frobeniusNorm(), 1e-12);
  // and it is a real motion, compensated by a rotation about y (eq. 21).
  EXPECT_GT(std::fabs(v[4]), 1e-3);
}

TEST(TrajectoryTracking, TrackingErrorIsFedBackThroughTheGradient) {
  OnePoint f(cdMo, cdMo);
  TaskFunction task;
  task.addFeature(f.s, f.s_d);
  task.setLambda(0.5);
  TrajectorySchedule schedule({{0, 0.05, 10, 20}});
  schedule.setWeights(task.freeMotionProjector());
  EXPECT_FALSE(schedule.active(9));
  EXPECT_TRUE(schedule.active(10));
  EXPECT_FALSE(schedule.active(20));
  EXPECT_EQ(schedule.phase(12), "vx=+0.05");
  // The camera did not move during two iterations: it lags 2 dt V behind.
  vpColVector still(6, 0.0);
  schedule.advance(10, still, 0.04);
  schedule.advance(11, still, 0.04);
  const SecondaryTerms terms = schedule.terms(12, 0.04);
  const double beta = schedule.weights()[0];
  EXPECT_NEAR(terms.g_s[0], -beta * 0.05 * 0.08, 1e-15);
  EXPECT_NEAR(terms.dg_s_dt[0], -beta * 0.05, 1e-15);
  // so it is commanded faster than V to catch up.
  const vpColVector v = task.computeControlLaw(&terms);
  EXPECT_GT(v[0], 0.05);
}

TEST(TrajectoryTracking, ConstrainedAxisIsReported) {
  FourPoints f(cdMo, cdMo);  // rigid: no free motion at all
  TaskFunction task;
  f.addTo(task);
  TrajectorySchedule schedule({{cameraAxisIndex("wz"), 0.1, 0, 10}});
  try {
    schedule.setWeights(task.freeMotionProjector());
    FAIL() << "expected an error for a constrained axis";
  } catch (const std::invalid_argument &error) {
    EXPECT_NE(std::string(error.what()).find("wz"), std::string::npos) << error.what();
  }
}

TEST(TrajectoryTracking, AxisNames) {
  EXPECT_EQ(cameraAxisIndex("vx"), 0);
  EXPECT_EQ(cameraAxisIndex("wz"), 5);
  EXPECT_EQ(cameraAxisIndex("vw"), -1);
  EXPECT_EQ(cameraAxisName(4), "wy");
}

TEST(TrajectoryTracking, CylinderTurnsAroundItsAxisAsInEquation21) {
  // Paper §4.1 at s = s_d: the secondary task vx = V gives, after projection,
  // T_c = β V (I − W⁺W) 1_x = V (1, 0, 0, 0, λ_ρ/α_d, 0) with β = β_paper/α_d².
  const double r = 0.04, zd = 1.0, V = 0.05;
  vpCylinder cylinder(0, 1, 0, 0, 0, zd, r);
  cylinder.track(vpHomogeneousMatrix());
  vpFeatureLine s1, s2, sd1, sd2;
  buildCylinderLimbs(cylinder, s1, s2);
  buildCylinderLimbs(cylinder, sd1, sd2);
  TaskFunction task;
  task.addFeature(s1, sd1);
  task.addFeature(s2, sd2);
  task.setLambda(0.5);
  TrajectorySchedule schedule({{0, V, 0, 10}});
  const vpMatrix P = task.freeMotionProjector();
  schedule.setWeights(P);
  const double rho_d = -r / std::sqrt(zd * zd - r * r), alpha_d = 1 + rho_d * rho_d;
  const double lambda_rho = -zd / (zd * zd - r * r), beta_paper = lambda_rho * lambda_rho + alpha_d * alpha_d;
  // (I − W⁺W) after eq. (18).
  EXPECT_NEAR(P[0][0], alpha_d * alpha_d / beta_paper, 1e-12);
  EXPECT_NEAR(P[0][4], lambda_rho * alpha_d / beta_paper, 1e-12);
  EXPECT_NEAR(P[1][1], 1.0, 1e-12);
  EXPECT_NEAR(schedule.weights()[0], beta_paper / (alpha_d * alpha_d), 1e-12);
  const SecondaryTerms terms = schedule.terms(0, 0.04);
  const vpColVector v = task.computeControlLaw(&terms);
  EXPECT_NEAR(v[0], V, 1e-12);
  EXPECT_NEAR(v[4], V * lambda_rho / alpha_d, 1e-12);
  for (int i : {1, 2, 3, 5}) EXPECT_NEAR(v[i], 0.0, 1e-12);
}

TEST(TrajectoryTracking, TheConstrainedSegmentIsNamed) {
  // The cylinder leaves vx (turning around it) and vy free, not vz.
  vpCylinder cylinder(0, 1, 0, 0, 0, 1.0, 0.04);
  cylinder.track(vpHomogeneousMatrix());
  vpFeatureLine s1, s2, sd1, sd2;
  buildCylinderLimbs(cylinder, s1, s2);
  buildCylinderLimbs(cylinder, sd1, sd2);
  TaskFunction task;
  task.addFeature(s1, sd1);
  task.addFeature(s2, sd2);
  TrajectorySchedule schedule({{cameraAxisIndex("vx"), 0.05, 0, 10}, {cameraAxisIndex("vz"), 0.05, 10, 20}});
  try {
    schedule.setWeights(task.freeMotionProjector());
    FAIL() << "vz is constrained by the cylinder";
  } catch (const ConstrainedAxis &error) {
    EXPECT_EQ(error.segment, 1u);
    EXPECT_NE(std::string(error.what()).find("vz"), std::string::npos);
  }
}

TEST(TaskFunction, StaysEqualToVpServoOverIterations) {
  // L at s_d is kept between iterations: the law must still follow the
  // features as they change, in every mode.
  const std::pair<vpServo::vpServoIteractionMatrixType, InteractionMode> modes[] = {
      {vpServo::DESIRED, InteractionMode::Desired}, {vpServo::CURRENT, InteractionMode::Current}};
  for (const auto &[visp_mode, our_mode] : modes) {
    FourPoints f(cMo, cdMo);
    vpServo servo;
    servo.setServo(vpServo::EYEINHAND_CAMERA);
    servo.setInteractionMatrixType(visp_mode, vpServo::PSEUDO_INVERSE);
    servo.setLambda(0.5);
    f.addTo(servo);
    TaskFunction task;
    task.setInteractionMode(our_mode);
    task.setLambda(0.5);
    f.addTo(task);
    vpHomogeneousMatrix pose = cMo;
    for (int k = 0; k < 5; ++k) {
      const vpColVector expected = servo.computeControlLaw();
      const vpColVector got = task.computeControlLaw();
      for (unsigned int i = 0; i < 6; ++i) EXPECT_NEAR(got[i], expected[i], 1e-10) << "iteration " << k;
      // Move the camera by the commanded velocity and update the current features.
      pose = vpExponentialMap::direct(got, 0.1).inverse() * pose;
      FourPoints moved(pose, cdMo);
      for (int p = 0; p < 4; ++p) f.s[p] = moved.s[p];
    }
  }
}
