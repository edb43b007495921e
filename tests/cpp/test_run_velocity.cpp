// Open loop against closed loop: `primservo simulate` logs the camera pose of
// every iteration; the same clean frames, rendered again from those poses and
// given to `primservo run`, must give the same features and the same velocity
// (same features in, same law out), within the tracking noise. Both init
// modes of run start the trackers from the image, simulate from the geometry.

#include "test_run_support.h"

#include "Cli.h"

namespace primservo {
namespace {

using namespace primservo::testing;

/// Re-renders simulate's frames from the poses in its log.
void renderFromSimulateLog(const std::string &task_path, const Csv &log, const std::string &dir) {
  const Task task = loadTask(task_path);
  Renderer renderer(task.scene, task.camera.cam, task.camera.width, task.camera.height, task.render.settings);
  fs::create_directories(dir);
  vpImage<unsigned char> I;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    const vpHomogeneousMatrix oMc(log.at(r, "cam_tx"), log.at(r, "cam_ty"), log.at(r, "cam_tz"), log.at(r, "cam_rx"),
                                  log.at(r, "cam_ry"), log.at(r, "cam_rz"));
    renderer.render(oMc.inverse(), I);
    char name[64];
    std::snprintf(name, sizeof name, "frame.%04d.png", static_cast<int>(r));
    vpImageIo::write(I, (fs::path(dir) / name).string());
  }
}

struct Comparison {
  double max_dv = 0, max_v = 0;
  double max_ds_px = 0;   ///< ρ, xc, yc (pixels) and θ (radians × 800, a pixel at the image's scale)
  double max_dmu_rel = 0;  ///< μ, relative
};

/// `names` of the features; μ is compared relatively, the others in pixels.
Comparison compareLogs(const Csv &sim, const Csv &run, const std::vector<std::string> &names) {
  Comparison c;
  EXPECT_EQ(sim.rows.size(), run.rows.size());
  for (size_t r = 0; r < std::min(sim.rows.size(), run.rows.size()); ++r) {
    EXPECT_EQ(run.at(r, "tracked"), 1) << "row " << r;
    for (const char *v : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) {
      c.max_dv = std::max(c.max_dv, std::fabs(run.at(r, v) - sim.at(r, v)));
      c.max_v = std::max(c.max_v, std::fabs(sim.at(r, v)));
    }
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string s = "s_" + std::to_string(i);
      const double d = std::fabs(std::remainder(run.at(r, s) - sim.at(r, s), 2 * M_PI));
      if (names[i] == "mu") c.max_dmu_rel = std::max(c.max_dmu_rel, d / std::fabs(sim.at(r, s)));
      else c.max_ds_px = std::max(c.max_ds_px, 800 * d);
    }
  }
  std::cout << "[ measured ] max |v_run - v_sim| = " << c.max_dv << " (max |v| " << c.max_v
            << "), max |s_run - s_sim| = " << c.max_ds_px << " px, mu " << 100 * c.max_dmu_rel << " %\n";
  return c;
}

void checkOpenLoopMatchesClosedLoop(const std::string &task_yaml) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", task_yaml);
  SimulateOptions sim;
  sim.task_path = task;
  sim.out_dir = dir / "sim";
  sim.quiet = true;
  ASSERT_EQ(runSimulate(sim), kExitOk);
  const Csv sim_log = readCsv(dir / "sim/log.csv");
  ASSERT_GT(sim_log.rows.size(), 10u);
  renderFromSimulateLog(task, sim_log, dir / "seq");

  RunOptions run;
  run.task_path = task;
  run.images = dir / "seq/frame.%04d.png";
  run.out_dir = dir / "run";
  run.quiet = true;
  ASSERT_EQ(runRecorded(run), kExitOk);
  const auto names = readJson(dir / "run/summary.json")["feature_names"].get<std::vector<std::string>>();
  const Comparison c = compareLogs(sim_log, readCsv(dir / "run/log.csv"), names);
  // Tracking noise: two trackers started differently on the same frames.
  EXPECT_LT(c.max_ds_px, 0.2);
  EXPECT_LT(c.max_dmu_rel, 0.02);
  EXPECT_LT(c.max_dv, 0.02 * c.max_v + 1e-4);
}

std::string withInitialPose(std::string yaml, const std::string &desired, const std::string &initial,
                            const std::string &extra) {
  const std::string key = "pose: {desired: " + desired + "}";
  yaml.replace(yaml.find(key), key.size(), "pose: {desired: " + desired + ", initial: " + initial + "}\n" + extra);
  yaml.replace(yaml.find("iterations: 100"), 15, "iterations: 60");
  return yaml;
}

TEST(RunVelocity, CylinderOpenLoopEqualsSimulateOnTheSameFrames) {
  // With the paper's trajectory-tracking secondary task switched on half way.
  checkOpenLoopMatchesClosedLoop(withInitialPose(cylinderTask("auto"), "[0, 0, 1, 0, 0, 0]",
                                                 "[0.06, 0.02, 1.25, 6, 12, 10]",
                                                 "secondary:\n  - {axis: vx, velocity: 0.05, from: 30, to: 60}\n"));
}

TEST(RunVelocity, SphereOpenLoopEqualsSimulateOnTheSameFrames) {
  checkOpenLoopMatchesClosedLoop(
      withInitialPose(sphereTask(), "[0, 0, 0.5, 0, 0, 0]", "[0.04, -0.03, 0.62, 5, -8, 10]", ""));
}

}  // namespace
}  // namespace primservo
