// The honest convergence criteria of summary.json (issue 12): per-feature
// thresholds (μ relative to μ_d), the pose error modulo the free motions, the
// vision phase and each secondary segment judged separately.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <visp3/core/vpExponentialMap.h>

#include "ConvergenceCriteria.h"
#include "Subprocess.h"
#include "Task.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg) {
  return poseFromVector({tx, ty, tz, rx_deg, ry_deg, rz_deg});
}

/// Ker L of the paper's cylinder at s_d (z_d = 1 m): translation along y, rotation about y through (0, 0, 1).
vpMatrix cylinderKernel() {
  vpMatrix K(6, 2, 0.0);
  K[1][0] = 1;
  K[0][1] = -M_SQRT1_2;
  K[4][1] = M_SQRT1_2;
  return K;
}

std::string writeCriteriaTask(const std::string &name, const std::string &text) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

nlohmann::json simulateSummary(const std::string &task_path, const std::string &name) {
  const std::string out = ::testing::TempDir() + "criteria_" + name;
  std::filesystem::remove_all(out);
  const ProcessResult r = runPrimservo("simulate " + task_path + " --out " + out + " -q");
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(readFile(out + "/summary.json"));
}

const char *kSphere = R"(name: sphere
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: sphere, center: [0, 0, 0], radius: 0.018}
pose:
  desired: [0, 0, 0.5, 0, 0, 0]
)";

}  // namespace

TEST(FeatureThresholds, PositionsAbsoluteMomentsRelativeToDesired) {
  const auto t = featureThresholds({"xc", "yc", "mu"}, {0.01, 0, 1.3e-3}, 1e-3);
  EXPECT_DOUBLE_EQ(t[0], 1e-3);
  EXPECT_DOUBLE_EQ(t[1], 1e-3);
  EXPECT_DOUBLE_EQ(t[2], kMomentRelativeTolerance * 1.3e-3);
  const auto e = featureThresholds({"0:x", "0:y", "0:n20", "0:n11", "0:n02"}, {0, 0, 0.04, 0, 0.01}, 1e-3);
  EXPECT_DOUBLE_EQ(e[2], 0.02 * 0.04);
  EXPECT_DOUBLE_EQ(e[3], 0.02 * std::sqrt(0.04 * 0.01));
}

TEST(FeatureError, LineAnglesWrapped) {
  const auto e = featureError({"rho1", "theta1"}, {1e-4, 2 * M_PI - 1e-3});
  EXPECT_DOUBLE_EQ(e[0], 1e-4);
  EXPECT_NEAR(e[1], -1e-3, 1e-12);
}

TEST(PoseError, FreeMotionsOfTheCylinderDoNotCount) {
  const vpHomogeneousMatrix cdMo = pose(0, 0, 1, 0, 0, 0);
  // Slide 12 cm along the axis and turn 25° about it: still on the desired linkage.
  vpColVector free(6, 0.0);
  free[1] = 0.12;
  vpColVector turn(6, 0.0);
  turn[0] = -1.0 * vpMath::rad(25);  // rotation about y through (0, 0, 1): v = −ω × p
  turn[4] = vpMath::rad(25);
  const vpHomogeneousMatrix cdMc = vpExponentialMap::direct(free) * vpExponentialMap::direct(turn);
  const vpHomogeneousMatrix cMo = cdMc.inverse() * cdMo;
  const PoseError on = poseErrorModuloFreeMotions(cdMo, cMo, cylinderKernel());
  EXPECT_LT(on.translation_mm, 1e-6);
  EXPECT_LT(on.rotation_deg, 1e-6);
  // Without the kernel the same displacement is a large error.
  const PoseError raw = poseErrorModuloFreeMotions(cdMo, cMo, vpMatrix());
  EXPECT_GT(raw.translation_mm, 100.0);
  EXPECT_NEAR(raw.rotation_deg, 25.0, 1e-9);
}

TEST(PoseError, ConstrainedMotionsCount) {
  const vpHomogeneousMatrix cdMo = pose(0, 0, 1, 0, 0, 0);
  // 7 mm further from the axis and a 1.5° tilt about x: both constrained by the cylinder.
  const vpHomogeneousMatrix cMo = pose(0.0, 0.0, 1.007, 1.5, 0, 0);
  const PoseError e = poseErrorModuloFreeMotions(cdMo, cMo, cylinderKernel());
  EXPECT_NEAR(e.rotation_deg, 1.5, 1e-6);
  EXPECT_NEAR(e.translation_mm, 7.0, 0.5);  // the tilt moves the camera's centre by a little as well
}

TEST(JudgeRun, VisionPhaseAndSegmentsJudgedSeparately) {
  RunHistory h;
  JudgeInput in;
  in.names = {"rho1", "theta1"};
  in.s_d = {-0.04, 0};
  in.segments = {{0, 0.05, 10, 20}};
  in.iterations_done = 20;
  for (int k = 0; k < 20; ++k) {
    h.iteration.push_back(k);
    const double e = k < 5 ? 0.1 : (k < 10 ? 5e-4 : 1.5e-3);  // within 2e-3 during the segment
    h.error.push_back({e, 0});
    h.velocity.push_back({k < 10 ? 0.0 : 0.05, 0, 0, 0, 0, 0});
  }
  nlohmann::json j = judgeRun(h, in);
  EXPECT_TRUE(j["converged"].get<bool>()) << j.dump();
  EXPECT_EQ(j["convergence_iteration"], 5);
  EXPECT_EQ(j["phases"].size(), 2u);
  EXPECT_NEAR(j["phases"][1]["speed_ratio"].get<double>(), 1.0, 1e-12);
  // 3 % too slow: the segment fails, and the run with it.
  for (int k = 10; k < 20; ++k) h.velocity[k][0] = 0.0485;
  j = judgeRun(h, in);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_TRUE(j["phases"][0]["met"].get<bool>());
  EXPECT_FALSE(j["phases"][1]["met"].get<bool>());
  // The error leaking to 2.5e-3 during the segment fails it too.
  for (int k = 10; k < 20; ++k) h.velocity[k][0] = 0.05;
  h.error[15][0] = 2.5e-3;
  EXPECT_FALSE(judgeRun(h, in)["phases"][1]["met"].get<bool>());
  // Out of threshold at the end of the vision phase: no convergence iteration.
  h.error[15][0] = 0;
  h.error[9][0] = 2e-3;
  j = judgeRun(h, in);
  EXPECT_TRUE(j["convergence_iteration"].is_null());
  EXPECT_FALSE(j["converged"].get<bool>());
}

TEST(SimulateCriteria, SphereTwentyFiveCentimetresTooFarIsNotConverged) {
  // Centred, 25 cm too far: ‖s − s_d‖ = |μ − μ_d| ≈ 7e-4 is under the old 1e-3 norm, μ is 56 % off.
  const std::string task = writeCriteriaTask("sphere_far", std::string(kSphere) +
                                                       "  initial: [0, 0, 0.75, 0, 0, 0]\n"
                                                       "control: {lambda: 0.5, iterations: 3}\n");
  const nlohmann::json s = simulateSummary(task, "sphere_far");
  EXPECT_LT(s["final_err_norm"].get<double>(), 1e-3);
  EXPECT_FALSE(s["converged"].get<bool>());
  EXPECT_TRUE(s["convergence_iteration"].is_null());
  EXPECT_NEAR(s["pose_error"]["translation_mm"].get<double>(), 250.0, 10.0);
  EXPECT_NEAR(s["feature_thresholds"]["mu"].get<double>(), 0.02 * s["desired_features_rad"][2].get<double>(), 1e-12);
}

TEST(SimulateCriteria, ConvergedSphereHasSmallPoseError) {
  const std::string task = writeCriteriaTask("sphere_near", std::string(kSphere) +
                                                        "  initial: [0.02, -0.01, 0.56, 0, 0, 0]\n"
                                                        "control: {lambda: 1.0, iterations: 120}\n");
  const nlohmann::json s = simulateSummary(task, "sphere_near");
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump();
  EXPECT_LT(s["pose_error"]["translation_mm"].get<double>(), 3.0);
  EXPECT_LT(s["pose_error"]["rotation_deg"].get<double>(), 0.5);
}

TEST(SimulateCriteria, CylinderScheduleJudgesEachSegment) {
  const nlohmann::json s = simulateSummary(PRIMSERVO_SOURCE_DIR "/data/tasks/cylinder.yaml", "cylinder");
  ASSERT_EQ(s["phases"].size(), 3u);
  EXPECT_EQ(s["phases"][0]["to"], 200);
  for (const auto &phase : s["phases"]) EXPECT_TRUE(phase["met"].get<bool>()) << phase.dump();
  EXPECT_NEAR(s["phases"][1]["speed_ratio"].get<double>(), 1.0, 0.02);
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_LT(s["pose_error"]["translation_mm"].get<double>(), 5.0);
}

TEST(DesiredDepth, CylinderHonoursItInLAtDesired) {
  // The same s_d with the axis taken 2 m away in L at s_d: the free rotation about the axis then
  // passes through (0, 0, 2), as Ker L at s_d says (before, the depth followed only the radius).
  const std::string base = R"(name: cyl
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 2.0}
pose:
  desired: [0, 0, 1, 0, 0, 0]
)";
  for (const std::string extra : {"", "desired_depth: 2.0\n", "desired_features: [-0.04003204, 0, -0.04003204, 180]\ndesired_depth: 2.0\n"}) {
    const ProcessResult r = runPrimservo("linkage " + writeCriteriaTask("cyl_depth", base + extra) + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const std::string expected = extra.empty() ? "(0.000, 0.000, 1.000)" : "(0.000, 0.000, 2.000)";
    bool found = false;
    for (const auto &m : j["free_motions"]) found = found || m.get<std::string>().find(expected) != std::string::npos;
    EXPECT_TRUE(found) << extra << r.out;
  }
}
