// The control step: primservo's task function (visp_ext TaskFunction, L at
// s_d with L⁺ and W⁺ kept) against vpServo::computeControlLaw() (DESIRED,
// PSEUDO_INVERSE) on the same two cylinder-limb features, moved along 200
// poses. Interleaved, median thread CPU time per step; the two velocities
// are compared too (they must agree: W = L).
//
//   bench_control [--steps N]   → one JSON object on stdout

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpMath.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/vs/vpServo.h>

#include "BenchClock.h"
#include "visp_ext/TaskFunction.h"

using namespace primservo;
using primservo::bench::cpuMicroseconds;
using primservo::bench::median;

namespace {

void limbs(const vpHomogeneousMatrix &cMo, vpFeatureLine &l1, vpFeatureLine &l2) {
  vpCylinder cylinder(0, 1, 0, 0, 0, 0, 0.04);
  cylinder.track(cMo);
  vpFeatureBuilder::create(l1, cylinder, vpCylinder::line1);
  vpFeatureBuilder::create(l2, cylinder, vpCylinder::line2);
}

}  // namespace

int main(int argc, char **argv) {
  int steps = 2000;
  for (int k = 1; k + 1 < argc; ++k)
    if (!std::strcmp(argv[k], "--steps")) steps = std::stoi(argv[k + 1]);
  const vpHomogeneousMatrix cdMo(0, 0, 1, 0, 0, 0);
  std::vector<std::array<double, 4>> current;  // (ρ1, θ1, ρ2, θ2) along a path towards s_d
  for (int k = 0; k < 200; ++k) {
    const double f = 1.0 - k / 200.0;
    vpFeatureLine a, b;
    limbs(vpHomogeneousMatrix(0.06 * f, 0.02 * f, 1 + 0.25 * f, vpMath::rad(6 * f), vpMath::rad(12 * f), vpMath::rad(10 * f)), a, b);
    current.push_back({a.getRho(), a.getTheta(), b.getRho(), b.getTheta()});
  }
  vpFeatureLine s1, s2, sd1, sd2;
  limbs(cdMo, sd1, sd2);
  limbs(cdMo, s1, s2);

  TaskFunction ours;
  ours.addFeature(s1, sd1);
  ours.addFeature(s2, sd2);
  ours.setLambda(1.0);
  ours.setInteractionMode(InteractionMode::Desired);

  vpServo servo;
  servo.setServo(vpServo::EYEINHAND_CAMERA);
  servo.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
  servo.setLambda(1.0);
  servo.addFeature(s1, sd1);
  servo.addFeature(s2, sd2);

  std::vector<double> t_ours, t_servo;
  double max_difference = 0;
  for (int k = 0; k < steps; ++k) {
    const auto &c = current[k % current.size()];
    s1.buildFrom(c[0], c[1]);
    s2.buildFrom(c[2], c[3]);
    double t0 = cpuMicroseconds();
    const vpColVector v_ours = ours.computeControlLaw();
    t_ours.push_back(cpuMicroseconds() - t0);
    t0 = cpuMicroseconds();
    const vpColVector v_servo = servo.computeControlLaw();
    t_servo.push_back(cpuMicroseconds() - t0);
    for (unsigned i = 0; i < 6; ++i) max_difference = std::max(max_difference, std::fabs(v_ours[i] - v_servo[i]));
  }
  const double m_ours = median(t_ours), m_servo = median(t_servo);
  std::printf("{\"steps\": %d, \"features\": 4, \"task_function_us\": %.3f, \"vpservo_us\": %.3f, \"ratio\": %.3f, "
              "\"max_velocity_difference\": %.3g}\n",
              steps, m_ours, m_servo, m_ours / m_servo, max_difference);
  return 0;
}
