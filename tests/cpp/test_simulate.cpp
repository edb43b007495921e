// primservo simulate reproduces the paper's §4 from rendered images: the
// shipped tasks converge as the paper shows, checked on the logged numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "Subprocess.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

/// log.csv as columns by name.
struct Log {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  size_t column(const std::string &name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error("no column " + name);
  }
  double at(size_t row, const std::string &name) const { return rows.at(row).at(column(name)); }
};

Log readLog(const std::string &dir) {
  std::ifstream file(dir + "/log.csv");
  Log log;
  std::string line, cell;
  std::getline(file, line);
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) log.header.push_back(cell);
  while (std::getline(file, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    while (std::getline(row, cell, ',')) values.push_back(std::stod(cell));
    log.rows.push_back(values);
  }
  return log;
}

nlohmann::json readSummary(const std::string &dir) { return nlohmann::json::parse(readFile(dir + "/summary.json")); }

/// Runs a shipped task once and keeps its output. ctest runs every test in a
/// process of its own (two at a time), so a finished run is shared through a
/// cache folder that is only ever replaced whole (rename), and is reused when
/// it is newer than this test binary and the task file.
const std::string &simulated(const std::string &task) {
  static std::map<std::string, std::string> done;
  auto it = done.find(task);
  if (it != done.end()) return it->second;
  const std::string key = std::to_string(std::hash<std::string>{}(std::string(PRIMSERVO_EXECUTABLE)));
  const std::string cache = ::testing::TempDir() + "primservo_simulate_" + task + "_" + key;
  auto fresh = [&](const std::string &dir) {
    std::error_code error;
    const auto t = std::filesystem::last_write_time(std::filesystem::path(dir) / "summary.json", error);
    return !error && t > std::filesystem::last_write_time("/proc/self/exe") &&
           t > std::filesystem::last_write_time(shippedTask(task));
  };
  if (fresh(cache)) return done[task] = cache;
  const std::string mine = cache + ".run" + std::to_string(::getpid());
  std::filesystem::remove_all(mine);
  SimulateOptions options;
  options.task_path = shippedTask(task);
  options.out_dir = mine;
  options.quiet = true;
  EXPECT_EQ(runSimulate(options), 0);
  std::error_code error;
  if (!fresh(cache)) std::filesystem::remove_all(cache, error);  // stale: nobody reads it
  std::filesystem::rename(mine, cache, error);
  return done[task] = error ? mine : cache;
}


}  // namespace

TEST(SimulateCylinder, ConvergesBeforeIteration200) {
  const Log log = readLog(simulated("cylinder"));
  const auto summary = readSummary(simulated("cylinder"));
  ASSERT_EQ(log.rows.size(), 630u);
  EXPECT_FALSE(summary["tracking_lost"].get<bool>());
  EXPECT_EQ(summary["linkage"], "cylindrical");
  EXPECT_EQ(summary["linkage_paper"], "prismatic/revolute");
  EXPECT_LT(log.at(199, "err_norm"), 1e-3);
  EXPECT_LT(summary["convergence_iteration"].get<int>(), 200);
  // Exponential decay: the error halves at least every 60 iterations early on.
  EXPECT_GT(log.at(0, "err_norm"), 0.1);
  EXPECT_LT(log.at(60, "err_norm"), 0.5 * log.at(0, "err_norm"));
  EXPECT_LT(log.at(120, "err_norm"), 0.5 * log.at(60, "err_norm"));
}

TEST(SimulateCylinder, TurnsAroundTheCylinderDuringTheSecondaryTask) {
  const Log log = readLog(simulated("cylinder"));
  const double rho_d = -0.04 / std::sqrt(1 - 0.04 * 0.04), alpha_d = 1 + rho_d * rho_d;
  const double lambda_rho = -1.0 / (1 - 0.04 * 0.04);
  struct Segment {
    int from, to;
    double V;
  };
  for (const Segment &s : {Segment{210, 380, 0.05}, Segment{430, 630, -0.05}}) {
    for (int k = s.from; k < s.to; ++k) {
      EXPECT_NEAR(log.at(k, "v_x"), s.V, 0.02 * std::fabs(s.V)) << "iteration " << k;
      // The compensating rotation of eq. (21): ωy = V λ_ρ / α_d.
      EXPECT_NEAR(log.at(k, "w_y"), s.V * lambda_rho / alpha_d, 0.02 * std::fabs(s.V)) << "iteration " << k;
      EXPECT_LT(log.at(k, "err_norm"), 2e-3) << "iteration " << k;
    }
  }
  // The camera really moved around the cylinder: its distance to the axis
  // stayed 1 m while it swept an arc (camera pose in the object frame).
  const double x0 = log.at(200, "cam_tx"), z0 = log.at(200, "cam_tz");
  const double x1 = log.at(379, "cam_tx"), z1 = log.at(379, "cam_tz");
  EXPECT_NEAR(std::hypot(x1, z1), 1.0, 2e-3);
  EXPECT_GT(std::hypot(x1 - x0, z1 - z0), 0.3);  // ~180 × 0.04 s × 5 cm/s = 0.36 m of arc
}

TEST(SimulateCylinder, TrackedLimbsFollowTheGeometry) {
  const Log log = readLog(simulated("cylinder"));
  const double px = 800;
  for (size_t k = 0; k < log.rows.size(); ++k) {
    for (int i : {0, 2}) EXPECT_LT(std::fabs(log.at(k, "s_" + std::to_string(i)) - log.at(k, "gt_" + std::to_string(i))) * px, 0.5);
    for (int i : {1, 3})
      EXPECT_LT(std::fabs(log.at(k, "s_" + std::to_string(i)) - log.at(k, "gt_" + std::to_string(i))) * 180 / M_PI, 0.2);
  }
}

TEST(SimulateSphere, ReachesFiftyCentimetresCentred) {
  const std::string dir = simulated("sphere");
  const Log log = readLog(dir);
  const auto summary = readSummary(dir);
  EXPECT_EQ(summary["linkage"], "ball-and-socket");
  const size_t last = log.rows.size() - 1;
  EXPECT_LT(log.at(last, "err_norm"), 1e-3);
  const double distance = std::sqrt(std::pow(log.at(last, "cam_tx"), 2) + std::pow(log.at(last, "cam_ty"), 2) +
                                    std::pow(log.at(last, "cam_tz"), 2));
  EXPECT_NEAR(distance, 0.5, 2e-3);
  EXPECT_LT(std::hypot(log.at(last, "gt_0"), log.at(last, "gt_1")) * 800, 0.5);  // centred, in pixels
}

TEST(SimulateSphere, TrackedEllipseFollowsTheGeometry) {
  const Log log = readLog(simulated("sphere"));
  for (size_t k = 0; k < log.rows.size(); ++k) {
    EXPECT_LT(std::hypot(log.at(k, "s_0") - log.at(k, "gt_0"), log.at(k, "s_1") - log.at(k, "gt_1")) * 800, 0.5) << k;
    EXPECT_LT(std::fabs(log.at(k, "s_2") / log.at(k, "gt_2") - 1), 0.02) << k;
  }
}

TEST(SimulateSquare, ConvergesToTheDesiredPoseInSixDof) {
  const std::string dir = simulated("square");
  const Log log = readLog(dir);
  EXPECT_EQ(readSummary(dir)["linkage"], "rigid");
  const size_t last = log.rows.size() - 1;
  // Desired cdMo = [0, 0, 0.8, 0°, 0°, 20°]: the camera sits at (0, 0, −0.8) in
  // the object frame, turned −20° about z. At noise σ = 2 the pose it settles
  // at varies with the seed: 0.6–3.8 mm laterally and up to 0.27° over seeds
  // 1–6 (measured); the bounds are above that spread.
  EXPECT_NEAR(log.at(last, "cam_tx"), 0.0, 5e-3);
  EXPECT_NEAR(log.at(last, "cam_ty"), 0.0, 5e-3);
  EXPECT_NEAR(log.at(last, "cam_tz"), -0.8, 1e-3);
  const double deg = 180 / M_PI;
  EXPECT_NEAR(log.at(last, "cam_rx") * deg, 0.0, 0.35);
  EXPECT_NEAR(log.at(last, "cam_ry") * deg, 0.0, 0.35);
  EXPECT_NEAR(log.at(last, "cam_rz") * deg, -20.0, 0.1);
}

TEST(SimulateOutput, SummaryAndLogFollowTheInterface) {
  const std::string dir = simulated("sphere");
  const auto summary = readSummary(dir);
  for (const char *key : {"name", "mode", "iterations", "feature_names", "converged", "convergence_iteration",
                          "final_err_norm", "tracking_lost", "lost_at", "reason", "rank", "linkage", "timing_us"})
    EXPECT_TRUE(summary.contains(key)) << key;
  for (const char *stage : {"render", "track", "control"}) {
    EXPECT_GT(summary["timing_us"][stage]["median"].get<double>(), 0.0) << stage;
    EXPECT_GE(summary["timing_us"][stage]["p99"].get<double>(), summary["timing_us"][stage]["median"].get<double>());
  }
  EXPECT_EQ(summary["feature_names"], nlohmann::json({"xc", "yc", "mu"}));
  const Log log = readLog(dir);
  const std::vector<std::string> expected = {"iter", "t", "tracked", "err_norm", "s_0", "s_1", "s_2", "sd_0", "sd_1",
                                             "sd_2", "v_x", "v_y", "v_z", "w_x", "w_y", "w_z", "gt_0", "gt_1", "gt_2",
                                             "cam_tx", "cam_ty", "cam_tz", "cam_rx", "cam_ry", "cam_rz",
                                             // loop safety's columns, appended at the end (issue 9)
                                             "saturated", "vcmd_x", "vcmd_y", "vcmd_z", "wcmd_x", "wcmd_y", "wcmd_z"};
  EXPECT_EQ(log.header, expected);
  EXPECT_TRUE(std::filesystem::exists(dir + "/task.yaml"));
}

TEST(SimulateLoss, TargetLeavingTheImageStopsWithExitThree) {
  // The desired pose puts the sphere far outside the image: the loop drives it out.
  const std::string path = writeTask(
      "leaving", "camera: {px: 800, py: 800, u0: 320, v0: 240}\n"
                 "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.05}\n"
                 "pose: {desired: [0.5, 0, 0.6, 0, 0, 0], initial: [0, 0, 0.6, 0, 0, 0]}\n"
                 "control: {lambda: 1.0, iterations: 300}\n");
  const std::string out = ::testing::TempDir() + "leaving";
  std::filesystem::remove_all(out);
  const auto r = runPrimservo("simulate " + path + " --out " + out + " --quiet");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("tracking lost"), std::string::npos) << r.err;
  const auto summary = readSummary(out);
  EXPECT_TRUE(summary["tracking_lost"].get<bool>());
  const int lost_at = summary["lost_at"].get<int>();
  EXPECT_GT(lost_at, 0);
  EXPECT_FALSE(summary["reason"].get<std::string>().empty());
  // Every row up to the loss is there; the last says untracked with zero velocity.
  const Log log = readLog(out);
  ASSERT_EQ(log.rows.size(), static_cast<size_t>(lost_at + 1));
  EXPECT_EQ(log.at(lost_at, "tracked"), 0);
  for (const char *v : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) EXPECT_EQ(log.at(lost_at, v), 0.0);
  for (int k = 0; k < lost_at; ++k) EXPECT_EQ(log.at(k, "tracked"), 1);
}

TEST(SimulateFrames, SavesAnnotatedFrames) {
  const std::string out = ::testing::TempDir() + "frames";
  std::filesystem::remove_all(out);
  const auto r = runPrimservo("simulate " + shippedTask("sphere") + " --out " + out + " --iterations 20 --save-frames 10 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/frames/frame.0000.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/frames/frame.0010.png"));
  EXPECT_FALSE(std::filesystem::exists(out + "/frames/frame.0005.png"));
  EXPECT_EQ(readSummary(out)["iterations"], 20);
}

TEST(SimulateInteraction, CurrentAndMeanInteractionConvergeToo) {
  for (const std::string task : {"cylinder", "sphere"}) {
    for (const std::string mode : {"current", "mean"}) {
      std::string yaml = readFile(shippedTask(task));
      const auto at = yaml.find("interaction: desired");
      ASSERT_NE(at, std::string::npos);
      yaml.replace(at, std::string("interaction: desired").size(), "interaction: " + mode);
      const std::string path = writeTask(task + "_" + mode, yaml);
      const std::string out = ::testing::TempDir() + task + "_" + mode;
      std::filesystem::remove_all(out);
      const auto r = runPrimservo("simulate " + path + " --out " + out + " --iterations 240 -q");
      ASSERT_EQ(r.status, 0) << task << " " << mode << ": " << r.err;
      const auto summary = readSummary(out);
      EXPECT_TRUE(summary["converged"].get<bool>()) << task << " " << mode;
      EXPECT_LT(summary["final_err_norm"].get<double>(), 1e-3) << task << " " << mode;
    }
  }
}

TEST(SimulateModelError, RadiusErrorMovesTheFinalDistanceAsGeometryPredicts) {
  // The controller believes r = 1.8 cm; the world's sphere has r = 2 cm. The
  // loop regulates the image, so the camera stops where the true sphere looks
  // like the desired one: at z_d · r_true / r_model from its centre.
  const std::string path = writeTask(
      "radius_error", "camera: {px: 800, py: 800, u0: 320, v0: 240}\n"
                      "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n"
                      "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0.03, -0.02, 0.6, 4, -6, 8]}\n"
                      "control: {lambda: 1.0, iterations: 250}\n"
                      "render: {noise_sigma: 1.0, scene: [{radius: 0.02}]}\n");
  const std::string out = ::testing::TempDir() + "radius_error";
  std::filesystem::remove_all(out);
  const auto r = runPrimservo("simulate " + path + " --out " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const Log log = readLog(out);
  const size_t last = log.rows.size() - 1;
  const double distance = std::sqrt(std::pow(log.at(last, "cam_tx"), 2) + std::pow(log.at(last, "cam_ty"), 2) +
                                    std::pow(log.at(last, "cam_tz"), 2));
  EXPECT_NEAR(distance, 0.5 * 0.02 / 0.018, 3e-3);
  // The ground truth is the true sphere's: the tracked features still follow it.
  EXPECT_LT(std::fabs(log.at(last, "s_2") / log.at(last, "gt_2") - 1), 0.02);
}

TEST(SimulateMovingTarget, EstimatingTargetMotionRemovesTheTrackingLag) {
  // A sphere drifting at (2, 1, 0) cm/s: the proportional law alone lags
  // behind it (‖s − s_d‖ ≈ rate/λ); with ∂ê1/∂t from the α-β filter the lag goes.
  auto steady_error = [](bool estimate) {
    const std::string name = estimate ? "moving_estimated" : "moving_plain";
    const std::string path = writeTask(
        name, std::string("camera: {px: 800, py: 800, u0: 320, v0: 240}\n"
                          "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.03}\n"
                          "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0, 0, 0.5, 0, 0, 0]}\n"
                          "control: {lambda: 1.0, iterations: 250") +
                  (estimate ? ", target_motion: {alpha: 0.5, beta: 0.1}" : "") +
                  "}\ntarget: {velocity: [0.02, 0.01, 0], from: 20}\nrender: {noise_sigma: 2.0}\n");
    const std::string out = ::testing::TempDir() + name;
    std::filesystem::remove_all(out);
    const auto r = runPrimservo("simulate " + path + " --out " + out + " -q");
    EXPECT_EQ(r.status, 0) << r.err;
    const Log log = readLog(out);
    double worst = 0;
    for (size_t k = 150; k < log.rows.size(); ++k) worst = std::max(worst, log.at(k, "err_norm"));
    return worst;
  };
  const double plain = steady_error(false), estimated = steady_error(true);
  // rate/λ: the image of the sphere moves at |v|/z_d = 0.045 per second.
  EXPECT_NEAR(plain, std::hypot(0.02, 0.01) / 0.5, 0.01);
  EXPECT_LT(estimated, 1e-3);
  EXPECT_LT(estimated, plain / 20);
}

TEST(SimulateHorizontalEdges, HorizontalLimbsAndEdgesAreTracked) {
  // ViSP 3.5.0 is known to lose moving-edge sites near the 0°/180° mask
  // boundary on near-horizontal edges: a horizontal cylinder (turning around
  // it along vy) and an unrotated square must still be tracked to the pixel.
  std::string cylinder = readFile(shippedTask("cylinder"));
  for (const auto &[from, to] : {std::pair<std::string, std::string>{"axis: [0, 1, 0]", "axis: [1, 0, 0]"},
                                 {"axis: vx, velocity: 0.05", "axis: vy, velocity: 0.05"},
                                 {"axis: vx, velocity: -0.05", "axis: vy, velocity: -0.05"}}) {
    const auto at = cylinder.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    cylinder.replace(at, from.size(), to);
  }
  std::string square = readFile(shippedTask("square"));
  for (const auto &[from, to] : {std::pair<std::string, std::string>{"desired: [0, 0, 0.8, 0, 0, 20]", "desired: [0, 0, 0.8, 0, 0, 0]"},
                                 {"initial: [0.05, -0.03, 1.0, 8, -6, 35]", "initial: [0.05, -0.03, 1.0, 8, -6, 3]"}}) {
    const auto at = square.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    square.replace(at, from.size(), to);
  }
  for (const auto &[name, yaml] : {std::pair<std::string, std::string>{"horizontal_cylinder", cylinder}, {"level_square", square}}) {
    const std::string out = ::testing::TempDir() + name;
    std::filesystem::remove_all(out);
    const auto r = runPrimservo("simulate " + writeTask(name, yaml) + " --out " + out + " -q");
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    const Log log = readLog(out);
    EXPECT_LT(log.at(log.rows.size() - 1, "err_norm"), 1e-3) << name;
    const size_t n = readSummary(out)["feature_names"].size();
    for (size_t k = 0; k < log.rows.size(); ++k)
      for (size_t i = 0; i < n; i += 2)
        EXPECT_LT(std::fabs(log.at(k, "s_" + std::to_string(i)) - log.at(k, "gt_" + std::to_string(i))) * 800, 0.5)
            << name << " iteration " << k << " feature " << i;
  }
}
