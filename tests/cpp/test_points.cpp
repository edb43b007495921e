// The point (paper eq. 4) end to end, issue 13 point 8 and the check of
// issue 11.5's "how to add a primitive": the classic 4-point IBVS task
// (data/tasks/points.yaml) converges in simulate, run tracks the dots of a
// rendered sequence within a pixel of the truth, and its linkage is rigid.

#include "test_run_support.h"

#include <sstream>

#include <visp3/core/vpPoint.h>

#include "LinkageCommand.h"

namespace primservo {
namespace {

using namespace primservo::testing;

constexpr double kPx = 800;

std::string pointsTask() { return std::string(PRIMSERVO_SOURCE_DIR) + "/data/tasks/points.yaml"; }

TEST(Points, ShippedTaskConvergesToTheDesiredPoseInSimulate) {
  TempDir dir;
  SimulateOptions options;
  options.task_path = pointsTask();
  options.out_dir = dir / "out";
  options.quiet = true;
  ASSERT_EQ(runSimulate(options), 0);
  const nlohmann::json summary = readJson(dir / "out/summary.json");
  EXPECT_TRUE(summary["converged"].get<bool>());
  EXPECT_FALSE(summary["tracking_lost"].get<bool>());
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_FALSE(log.rows.empty());
  const size_t last = log.rows.size() - 1;
  for (int i = 0; i < 8; ++i) {
    const std::string k = std::to_string(i);
    // Tracked dots at the end: on s_d, and on the geometry's image of each point.
    EXPECT_NEAR(log.at(last, "s_" + k), log.at(last, "sd_" + k), 0.5 / kPx) << "feature " << i;
    EXPECT_NEAR(log.at(last, "s_" + k), log.at(last, "gt_" + k), 0.5 / kPx) << "feature " << i;
  }
  // Desired cdMo = [0, 0, 0.8, 0, 0, 0]: the camera at (0, 0, −0.8) in the object frame, not turned.
  EXPECT_NEAR(log.at(last, "cam_tx"), 0.0, 3e-3);
  EXPECT_NEAR(log.at(last, "cam_ty"), 0.0, 3e-3);
  EXPECT_NEAR(log.at(last, "cam_tz"), -0.8, 3e-3);
  for (const char *r : {"cam_rx", "cam_ry", "cam_rz"}) EXPECT_NEAR(vpMath::deg(log.at(last, r)), 0.0, 0.3) << r;
}

TEST(Points, RunTracksEveryDotWithinAPixelOfTheTruth) {
  TempDir dir;
  // The camera approaches and turns: the dots drift by up to ~2 px a frame.
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < 40; ++k) poses.push_back(pose(0.04 - 0.001 * k, -0.02 + 0.0005 * k, 1.0 - 0.004 * k, 6, -4, 20 - 0.4 * k));
  const Task shipped = loadTask(pointsTask());
  std::ostringstream init;  // each dot's centre in the first frame, from the geometry
  std::string text = std::string("name: run-points\n") + kCamera + "scene:\n";
  for (const auto &primitive : shipped.scene) {
    const auto &p = std::get<PointPrimitive>(primitive);
    vpPoint P(p.position[0], p.position[1], p.position[2]);
    P.track(poses[0]);
    std::ostringstream line;
    line << "  - {type: point, position: [" << p.position[0] << ", " << p.position[1] << ", " << p.position[2]
         << "], init: [[" << 320 + kPx * P.get_x() << ", " << 240 + kPx * P.get_y() << "]]}\n";
    text += line.str();
  }
  text += "pose: {desired: [0, 0, 0.8, 0, 0, 0]}\ncontrol: {lambda: 1.0, dt: 0.04, iterations: 40}\n";
  const std::string task = writeFile(dir / "task.yaml", text);
  RenderSettings settings;
  settings.background = 200;
  settings.noise_sigma = 2.0;
  const auto truth = renderSequence(task, poses, dir / "frames", settings);

  RunOptions options;
  options.task_path = task;
  options.images = dir / "frames/frame.%04d.png";
  options.out_dir = dir / "out";
  options.quiet = true;
  ASSERT_EQ(runRecorded(options), 0);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), poses.size());
  for (size_t r = 0; r < log.rows.size(); ++r) EXPECT_EQ(log.at(r, "tracked"), 1) << "row " << r;
  const Task loaded = loadTask(task);
  ServoSession session(loaded);
  const FeatureErrors errors = compareToTruth(log, session.featureNames(), truth, kPx);
  ASSERT_EQ(errors.worst.size(), 8u);
  for (const auto &[name, worst] : errors.worst) EXPECT_LT(worst, 1.0) << name << " (px): " << errors.str();
}

TEST(Points, ShippedTaskIsARigidLinkageOfRankSix) {
  LinkageOptions options;
  options.task_path = pointsTask();
  options.json = true;
  std::ostringstream out;
  ASSERT_EQ(runLinkage(options, out), 0);
  const nlohmann::json linkage = nlohmann::json::parse(out.str());
  EXPECT_EQ(linkage["rank"], 6);
  EXPECT_TRUE(linkage["kernel"].empty());
  EXPECT_EQ(linkage["linkage"], "rigid");
}

TEST(Points, SimulateRefusesADotBehindTheImageBorderAsALoss) {
  // A point outside the image at the start: the dot cannot be seeded (exit 3, not a crash).
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", std::string("name: off-image\n") + kCamera +
                                                            "scene:\n  - {type: point, position: [0.6, 0, 0]}\n"
                                                            "pose: {desired: [0, 0, 0.8, 0, 0, 0], initial: [0, 0, 0.8, 0, 0, 0]}\n"
                                                            "control: {lambda: 1.0, dt: 0.04, iterations: 5}\n"
                                                            "render: {background: 200}\n");
  SimulateOptions options;
  options.task_path = task;
  options.out_dir = dir / "out";
  options.quiet = true;
  EXPECT_EQ(runSimulate(options), 3);
  const nlohmann::json summary = readJson(dir / "out/summary.json");
  EXPECT_TRUE(summary["tracking_lost"].get<bool>());
}

}  // namespace
}  // namespace primservo
