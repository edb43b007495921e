// ∂ê1/∂t for a moving target (paper §3, eq. 12–13: "α-β-γ filter"): the
// estimate converges to the target's rate, and the camera's own motion is not
// mistaken for it.
#include <gtest/gtest.h>

#include "visp_ext/TargetMotionEstimator.h"

using namespace primservo;

namespace {

vpColVector vec(std::initializer_list<double> values) {
  vpColVector v(static_cast<unsigned>(values.size()));
  unsigned i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

}  // namespace

TEST(TargetMotionEstimator, ConvergesToAConstantTargetRate) {
  TargetMotionEstimator estimator({0.5, 0.1, 0.0});
  const double dt = 0.04;
  const vpColVector rate = vec({0.02, -0.01, 0.005});
  for (int k = 0; k < 200; ++k) estimator.update(rate * (k * dt), vpColVector(3, 0.0), dt);
  for (unsigned i = 0; i < 3; ++i) EXPECT_NEAR(estimator.rate()[i], rate[i], 1e-9);
}

TEST(TargetMotionEstimator, SubtractsWhatTheCameraCaused) {
  // e1 moves at target rate + camera rate; only the target's part is estimated.
  TargetMotionEstimator estimator({0.5, 0.1, 0.0});
  const double dt = 0.04;
  const vpColVector target = vec({0.01, 0.0}), camera = vec({-0.03, 0.02});
  vpColVector e1(2, 0.0);
  for (int k = 0; k < 200; ++k) {
    estimator.update(e1, camera, dt);
    e1 += (target + camera) * dt;
  }
  EXPECT_NEAR(estimator.rate()[0], 0.01, 1e-9);
  EXPECT_NEAR(estimator.rate()[1], 0.0, 1e-9);
}

TEST(TargetMotionEstimator, GammaFollowsAConstantAcceleration) {
  TargetMotionEstimator with_gamma({0.5, 0.2, 0.02}), without({0.5, 0.2, 0.0});
  const double dt = 0.04, a = 0.05;
  for (int k = 0; k < 400; ++k) {
    const double t = k * dt;
    with_gamma.update(vec({0.5 * a * t * t}), vec({0.0}), dt);
    without.update(vec({0.5 * a * t * t}), vec({0.0}), dt);
  }
  const double true_rate = a * 399 * dt;
  EXPECT_NEAR(with_gamma.rate()[0], true_rate, 1e-6);
  EXPECT_GT(std::fabs(without.rate()[0] - true_rate), 1e-3);  // an α-β filter lags a ramp
}

TEST(TargetMotionEstimator, FirstUpdateGivesZeroAndResetStartsAgain) {
  TargetMotionEstimator estimator;
  estimator.update(vec({1.0}), vec({0.0}), 0.04);
  EXPECT_EQ(estimator.rate()[0], 0.0);
  estimator.update(vec({1.1}), vec({0.0}), 0.04);
  EXPECT_GT(estimator.rate()[0], 0.0);
  estimator.reset();
  estimator.update(vec({5.0}), vec({0.0}), 0.04);
  EXPECT_EQ(estimator.rate()[0], 0.0);
}

TEST(TargetMotionEstimator, RejectsBadGains) {
  EXPECT_THROW(TargetMotionEstimator({0.0, 0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(TargetMotionEstimator({1.5, 0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(TargetMotionEstimator({0.5, -0.1, 0.0}), std::invalid_argument);
}
