// Primitives known only in the image (`line`, `ellipse` with desired_features)
// and several primitives in one scene, on rendered frames; and a video file as
// input. The ground truth is that of the rendered solid: a line tracked on a
// cylinder's limb is that limb, an ellipse tracked on a sphere has its centre.

#include "test_run_support.h"

#include <opencv2/videoio.hpp>
#include <visp3/core/vpImageConvert.h>

#include "Cli.h"

namespace primservo {
namespace {

using namespace primservo::testing;

constexpr double kPx = 800;

std::string imageOnlyTask(const std::string &scene, const std::vector<double> &desired) {
  std::ostringstream text;
  text << "name: image-only\n" << kCamera << "scene:\n" << scene << "desired_features: [";
  for (size_t i = 0; i < desired.size(); ++i) text << (i ? ", " : "") << desired[i];
  text << "]\ndesired_depth: 0.5\n";
  return text.str();
}

TEST(RunImagePrimitives, LineFromInitPointsOnACylinderLimb) {
  TempDir dir;
  const auto poses = cylinderTrajectory(25);
  const auto truth = renderSequence(writeFile(dir / "render.yaml", cylinderTask()), poses, dir / "seq");
  const Task cylinder = parseTask(cylinderTask(), "inline", ".");
  const TrackerSeed seed = seedFromGeometry(cylinder.scene[0], poses[0], cylinder.camera.cam, 640, 480);
  std::ostringstream scene;
  scene << "  - {type: line, init: [[" << seed.lines[0][0].get_u() << ", " << seed.lines[0][0].get_v() << "], ["
        << seed.lines[0][1].get_u() << ", " << seed.lines[0][1].get_v() << "]]}\n";
  // s_d near limb 1 so that (ρ, θ) is aligned like the ground truth.
  // desired_features are in the task file's units: θ in degrees.
  const std::string task = writeFile(dir / "task.yaml", imageOnlyTask(scene.str(), {truth[0][0], vpMath::deg(truth[0][1])}));
  RunOptions o;
  o.task_path = task;
  o.images = dir / "seq/frame.%04d.png";
  o.out_dir = dir / "out";
  o.quiet = true;
  ASSERT_EQ(runRecorded(o), kExitOk);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), poses.size());
  std::vector<std::vector<double>> limb1;
  for (const auto &t : truth) limb1.push_back({t[0], t[1]});
  const auto errors = compareToTruth(log, {"rho", "theta"}, limb1, kPx);
  std::cout << "[ measured ] " << errors.str() << "\n";
  EXPECT_LT(errors.worst.at("rho"), 0.5);
  EXPECT_LT(errors.worst.at("theta"), 0.2);
}

TEST(RunImagePrimitives, EllipseAutomaticOnASphere) {
  TempDir dir;
  const auto poses = sphereTrajectory(25);
  const auto truth = renderSequence(writeFile(dir / "render.yaml", sphereTask()), poses, dir / "seq");
  const std::string task = writeFile(
      dir / "task.yaml", imageOnlyTask("  - {type: ellipse, init: auto}\n", {0, 0, 0.0003, 0, 0.0003}));
  RunOptions o;
  o.task_path = task;
  o.images = dir / "seq/frame.%04d.png";
  o.out_dir = dir / "out";
  o.quiet = true;
  ASSERT_EQ(runRecorded(o), kExitOk);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), poses.size());
  double worst = 0;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    worst = std::max(worst, kPx * std::fabs(log.at(r, "s_0") - truth[r][0]));  // x vs xc
    worst = std::max(worst, kPx * std::fabs(log.at(r, "s_1") - truth[r][1]));  // y vs yc
  }
  std::cout << "[ measured ] ellipse centre worst " << worst << " px\n";
  EXPECT_LT(worst, 0.5);
  const auto summary = readJson(dir / "out/summary.json");
  EXPECT_EQ(summary["feature_names"], nlohmann::json::array({"x", "y", "n20", "n11", "n02"}));
}

TEST(RunImagePrimitives, CylinderAndSphereInOneScene) {
  TempDir dir;
  const std::string yaml = std::string("name: two\n") + kCamera +
                           "scene:\n"
                           "  - {type: cylinder, axis: [0, 1, 0], point: [-0.12, 0, 0], radius: 0.04, length: 2.0}\n"
                           "  - {type: sphere, center: [0.1, 0, 0], radius: 0.03}\n"
                           "pose: {desired: [0, 0, 1, 0, 0, 0]}\n"
                           "tracker: {sample_step: 3}\n";
  const std::string task = writeFile(dir / "task.yaml", yaml);
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < 20; ++k) poses.push_back(pose(0.01 + 0.0005 * k, 0.0, 1.0 - 0.003 * k, 2, 3 + 0.1 * k, 4));
  const auto truth = renderSequence(task, poses, dir / "seq");
  RunOptions o;
  o.task_path = task;
  o.images = dir / "seq/frame.%04d.png";
  o.out_dir = dir / "out";
  o.quiet = true;
  ASSERT_EQ(runRecorded(o), kExitOk);
  const auto summary = readJson(dir / "out/summary.json");
  const auto names = summary["feature_names"].get<std::vector<std::string>>();
  ASSERT_EQ(names.size(), 7u);
  const auto errors = compareToTruth(readCsv(dir / "out/log.csv"), names, truth, kPx);
  std::cout << "[ measured ] " << errors.str() << "\n";
  for (const char *name : {"0:rho1", "0:rho2", "1:xc", "1:yc"}) EXPECT_LT(errors.worst.at(name), 0.5) << name << " (px)";
  for (const char *name : {"0:theta1", "0:theta2"}) EXPECT_LT(errors.worst.at(name), 0.2) << name << " (deg)";
  EXPECT_EQ(summary["detected"].size(), 2u);
}

TEST(RunImagePrimitives, VideoFileInput) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const auto poses = cylinderTrajectory(15);
  const auto truth = renderSequence(task, poses, dir / "seq");
  cv::VideoWriter writer(dir / "seq.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(640, 480), true);
  ASSERT_TRUE(writer.isOpened());
  for (size_t k = 0; k < poses.size(); ++k) {
    vpImage<unsigned char> I;
    char name[64];
    std::snprintf(name, sizeof name, "seq/frame.%04d.png", static_cast<int>(k));
    vpImageIo::read(I, dir / name);
    cv::Mat grey, bgr;
    vpImageConvert::convert(I, grey);
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    writer.write(bgr);
  }
  writer.release();
  const Process p = runPrimservo("run " + task + " --images " + (dir / "seq.avi") + " --out " + (dir / "out") + " -q",
                                 dir / "err.txt");
  ASSERT_EQ(p.status, kExitOk) << p.err;
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), poses.size());
  // JPEG-compressed frames: a looser bound than on the PNG frames.
  const auto errors = compareToTruth(log, {"rho1", "theta1", "rho2", "theta2"}, truth, kPx);
  std::cout << "[ measured ] video (MJPG) " << errors.str() << "\n";
  EXPECT_LT(errors.worst.at("rho1"), 1.0);
  EXPECT_LT(errors.worst.at("rho2"), 1.0);
}

}  // namespace
}  // namespace primservo
