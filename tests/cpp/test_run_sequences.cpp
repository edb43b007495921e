// `primservo run` on sequences rendered along known camera trajectories: the
// features it logs are the ground truth within the accuracy (0.5 px in
// ρ, 0.2° in θ, 0.5 px for the ellipse centre), with init points from the
// task and with automatic detection, on clean frames and under real-world
// conditions (noise, blur, lighting gradient, occlusion, an ellipse cut by the
// image border); losses are re-detected once, or the run exits 3.

#include "test_run_support.h"

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpSphere.h>

#include "Cli.h"

namespace primservo {
namespace {

using namespace primservo::testing;

constexpr double kPx = 800;
constexpr double kRhoPx = 0.5, kThetaDeg = 0.2, kCentrePx = 0.5;

RunOptions runOptions(const std::string &task, const std::string &images, const std::string &out) {
  RunOptions o;
  o.task_path = task;
  o.images = images;
  o.out_dir = out;
  o.quiet = true;
  return o;
}

std::string point(const vpImagePoint &p) {
  std::ostringstream text;
  text << "[" << p.get_u() << ", " << p.get_v() << "]";
  return text.str();
}

/// The task's init block for the cylinder at cMo: two points on each limb.
std::string cylinderInitPoints(const vpHomogeneousMatrix &cMo) {
  const Task task = parseTask(cylinderTask(), "inline", ".");
  const TrackerSeed seed = seedFromGeometry(task.scene[0], cMo, task.camera.cam, 640, 480);
  return "[" + point(seed.lines[0][0]) + ", " + point(seed.lines[0][1]) + ", " + point(seed.lines[1][0]) + ", " +
         point(seed.lines[1][1]) + "]";
}

/// Points on the sphere's contour at cMo, keeping those inside the image (an arc when it is cut).
std::string sphereInitPoints(const vpHomogeneousMatrix &cMo, int count = 8) {
  const Task task = parseTask(sphereTask(), "inline", ".");
  const TrackerSeed seed = seedFromGeometry(task.scene[0], cMo, task.camera.cam, 640, 480);
  const double l11 = std::sqrt(seed.n20), l21 = seed.n11 / l11, l22 = std::sqrt(seed.n02 - l21 * l21);
  std::string list;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * M_PI * k / count, a = 2 * std::cos(t), b = 2 * std::sin(t);
    const double u = seed.ellipse_center.get_u() + l11 * a, v = seed.ellipse_center.get_v() + l21 * a + l22 * b;
    if (u < 2 || v < 2 || u > 637 || v > 477) continue;
    list += (list.empty() ? "[" : ", ") + std::string("[") + std::to_string(u) + ", " + std::to_string(v) + "]";
  }
  return list + "]";
}

struct Outcome {
  int status;
  Csv log;
  nlohmann::json summary;
  FeatureErrors errors;
};

Outcome runAndCompare(const TempDir &dir, const std::string &task_yaml, const std::vector<vpHomogeneousMatrix> &poses,
                      const RenderSettings &settings = {}, const FrameEdit &edit = {}) {
  const std::string task = writeFile(dir / "task.yaml", task_yaml);
  const auto truth = renderSequence(task, poses, dir / "seq", settings, edit);
  Outcome o;
  o.status = runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out"));
  o.log = readCsv(dir / "out/log.csv");
  o.summary = readJson(dir / "out/summary.json");
  o.errors = compareToTruth(o.log, o.summary["feature_names"].get<std::vector<std::string>>(), truth, kPx);
  std::cout << "[ measured ] worst |s - gt|: " << o.errors.str() << "\n";
  return o;
}

void expectCylinderAccuracy(const Outcome &o, size_t frames) {
  EXPECT_EQ(o.status, kExitOk);
  ASSERT_EQ(o.log.rows.size(), frames);
  for (const auto &row : o.log.rows) EXPECT_EQ(row[2], 1) << "frame " << row[0] << " not tracked";
  for (const char *rho : {"rho1", "rho2"}) EXPECT_LT(o.errors.worst.at(rho), kRhoPx) << rho << " (px)";
  for (const char *theta : {"theta1", "theta2"}) EXPECT_LT(o.errors.worst.at(theta), kThetaDeg) << theta << " (deg)";
}

void expectSphereAccuracy(const Outcome &o, size_t frames) {
  EXPECT_EQ(o.status, kExitOk);
  ASSERT_EQ(o.log.rows.size(), frames);
  for (const auto &row : o.log.rows) EXPECT_EQ(row[2], 1) << "frame " << row[0] << " not tracked";
  EXPECT_LT(o.errors.worst.at("xc"), kCentrePx) << "xc (px)";
  EXPECT_LT(o.errors.worst.at("yc"), kCentrePx) << "yc (px)";
}

// --- both init modes on clean sequences ---------------------------------------

TEST(RunSequences, CylinderOrbitAutomaticInit) {
  TempDir dir;
  const auto poses = cylinderTrajectory(40);
  const Outcome o = runAndCompare(dir, cylinderTask("auto"), poses);
  expectCylinderAccuracy(o, poses.size());
  ASSERT_EQ(o.summary["detected"].size(), 1u);
  EXPECT_EQ(o.summary["detected"][0]["mode"], "auto");
  EXPECT_EQ(o.summary["detected"][0]["lines"].size(), 2u);
  EXPECT_EQ(o.summary["mode"], "run");
  EXPECT_TRUE(o.summary["reinitialised_frames"].empty());
  EXPECT_FALSE(o.summary["tracking_lost"].get<bool>());
}

TEST(RunSequences, CylinderOrbitInitPoints) {
  TempDir dir;
  const auto poses = cylinderTrajectory(40);
  const Outcome o = runAndCompare(dir, cylinderTask(cylinderInitPoints(poses[0])), poses);
  expectCylinderAccuracy(o, poses.size());
  EXPECT_EQ(o.summary["detected"][0]["mode"], "points");
}

TEST(RunSequences, SphereApproachAutomaticInit) {
  TempDir dir;
  const auto poses = sphereTrajectory(40);
  const Outcome o = runAndCompare(dir, sphereTask(), poses);  // no init: automatic
  expectSphereAccuracy(o, poses.size());
  EXPECT_EQ(o.summary["detected"][0]["mode"], "auto");
  EXPECT_TRUE(o.summary["detected"][0].contains("ellipse"));
}

TEST(RunSequences, SphereApproachInitPoints) {
  TempDir dir;
  const auto poses = sphereTrajectory(40);
  const Outcome o = runAndCompare(dir, sphereTask(sphereInitPoints(poses[0])), poses);
  expectSphereAccuracy(o, poses.size());
  EXPECT_EQ(o.summary["detected"][0]["mode"], "points");
}

// --- real-world conditions -------------------------------------------------------

TEST(RunConditions, CylinderNoiseSigma5) {
  TempDir dir;
  RenderSettings settings;
  settings.noise_sigma = 5;
  settings.seed = 7;
  const auto poses = cylinderTrajectory(30);
  expectCylinderAccuracy(runAndCompare(dir, cylinderTask("auto"), poses, settings), poses.size());
}

TEST(RunConditions, SphereNoiseSigma5) {
  TempDir dir;
  RenderSettings settings;
  settings.noise_sigma = 5;
  settings.seed = 3;
  const auto poses = sphereTrajectory(30);
  expectSphereAccuracy(runAndCompare(dir, sphereTask("auto"), poses, settings), poses.size());
}

TEST(RunConditions, CylinderBlur) {
  TempDir dir;
  RenderSettings settings;
  settings.blur_sigma = 1.5;
  const auto poses = cylinderTrajectory(30);
  expectCylinderAccuracy(runAndCompare(dir, cylinderTask("auto"), poses, settings), poses.size());
}

TEST(RunConditions, CylinderLightingGradient) {
  TempDir dir;
  RenderSettings settings;
  settings.light_gradient = 60;
  settings.textured_background = true;
  const auto poses = cylinderTrajectory(30);
  expectCylinderAccuracy(runAndCompare(dir, cylinderTask("auto"), poses, settings), poses.size());
}

TEST(RunConditions, SphereLightingGradientAndBlur) {
  TempDir dir;
  RenderSettings settings;
  settings.light_gradient = 60;
  settings.blur_sigma = 1.0;
  const auto poses = sphereTrajectory(30);
  expectSphereAccuracy(runAndCompare(dir, sphereTask("auto"), poses, settings), poses.size());
}

TEST(RunConditions, CylinderWithPartlyOccludedLimb) {
  TempDir dir;
  const auto poses = cylinderTrajectory(30);
  const Task task = parseTask(cylinderTask(), "inline", ".");
  // A dark box over the middle third of the first limb, in every frame.
  const FrameEdit occlude = [&](int k, vpImage<unsigned char> &I) {
    const TrackerSeed seed = seedFromGeometry(task.scene[0], poses[k], task.camera.cam, 640, 480);
    const double u = 0.5 * (seed.lines[0][0].get_u() + seed.lines[0][1].get_u());
    for (int i = 170; i < 290; ++i)
      for (int j = static_cast<int>(u) - 15; j < static_cast<int>(u) + 15; ++j) I[i][j] = 20;
  };
  expectCylinderAccuracy(runAndCompare(dir, cylinderTask("auto"), poses, {}, occlude), poses.size());
}

TEST(RunConditions, SpherePartlyOutsideTheImage) {
  // The sphere's centre is 7 px from the left border (about 40% of its
  // contour outside the image): the tracker follows the visible arc.
  TempDir dir;
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < 30; ++k) poses.push_back(pose(-0.235 + 0.0004 * k, 0.01, 0.6, 0, 0, 0));
  const Outcome automatic = runAndCompare(dir, sphereTask("auto"), poses);
  expectSphereAccuracy(automatic, poses.size());
  TempDir dir2;
  const Outcome points = runAndCompare(dir2, sphereTask(sphereInitPoints(poses[0], 12)), poses);
  expectSphereAccuracy(points, poses.size());
}

// --- losses ------------------------------------------------------------------------

TEST(RunLosses, ReDetectionAfterALossRecovers) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  auto poses = cylinderTrajectory(20);
  // Frame 8 shows nothing (the cylinder hidden): a loss; the next frame is re-detected.
  const FrameEdit blank = [](int k, vpImage<unsigned char> &I) {
    if (k == 8) I = 60;
  };
  const auto truth = renderSequence(task, poses, dir / "seq", {}, blank);
  const int status = runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out"));
  EXPECT_EQ(status, kExitOk);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 20u);
  EXPECT_EQ(log.at(8, "tracked"), 0);
  for (const char *v : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) EXPECT_EQ(log.at(8, v), 0) << v;
  EXPECT_EQ(log.at(9, "tracked"), 1);
  const auto summary = readJson(dir / "out/summary.json");
  ASSERT_EQ(summary["reinitialised_frames"].size(), 1u);
  EXPECT_EQ(summary["reinitialised_frames"][0]["frame"], 9);
  EXPECT_EQ(summary["reinitialised_frames"][0]["iteration"], 9);
  EXPECT_EQ(summary["losses"][0]["frame"], 8);
  EXPECT_EQ(summary["losses"].size(), 1u);
  EXPECT_FALSE(summary["tracking_lost"].get<bool>());
  EXPECT_EQ(summary["detected"].size(), 2u);  // the first frame and the re-detection
  const auto errors = compareToTruth(log, summary["feature_names"].get<std::vector<std::string>>(), truth, kPx);
  EXPECT_LT(errors.worst.at("rho1"), kRhoPx);
}

namespace {

/// A bright vertical band (columns 520–600, full height): two straight edges
/// longer than the cylinder's limbs, far from where the cylinder is.
void paintBand(vpImage<unsigned char> &I) {
  for (unsigned v = 0; v < I.getHeight(); ++v)
    for (unsigned u = 520; u < 600; ++u) I[v][u] = 230;
}

}  // namespace

TEST(RunLosses, ReDetectionTakesTheContinuingPrimitiveNotAStrongerOneElsewhere) {
  // Frame 8 hides the cylinder (a loss); from frame 8 on a band with longer
  // edges (the cylinder's top third is hidden) stands 200 px away. Re-detection must take the cylinder where its
  // motion puts it, not the band that a whole-image detection would prefer.
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const FrameEdit edit = [](int k, vpImage<unsigned char> &I) {
    if (k == 8) I = 60;
    // From then on the top third is hidden: the cylinder's limbs are shorter than the band's edges.
    for (unsigned v = 0; k >= 8 && v < 160; ++v)
      for (unsigned u = 0; u < I.getWidth(); ++u) I[v][u] = 60;
    if (k >= 8) paintBand(I);
  };
  const auto truth = renderSequence(task, cylinderTrajectory(16), dir / "seq", {}, edit);
  EXPECT_EQ(runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out")), kExitOk);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 16u);
  EXPECT_EQ(log.at(8, "tracked"), 0);
  const auto summary = readJson(dir / "out/summary.json");
  ASSERT_EQ(summary["reinitialised_frames"].size(), 1u);
  EXPECT_EQ(summary["reinitialised_frames"][0]["frame"], 9);
  const auto errors = compareToTruth(log, summary["feature_names"].get<std::vector<std::string>>(), truth, kPx);
  EXPECT_LT(errors.worst.at("rho1"), kRhoPx) << "a tracked row is on the band";
  EXPECT_LT(errors.worst.at("rho2"), kRhoPx) << "a tracked row is on the band";
}

TEST(RunInit, AutoDetectionNearPointsOrInARegionTakesThatObject) {
  // A band with longer edges than the cylinder's limbs is in every frame: plain
  // `init: auto` takes the band; `near:` points on a limb, or a region around
  // the cylinder, take the cylinder.
  const FrameEdit edit = [](int, vpImage<unsigned char> &I) {
    for (unsigned v = 0; v < 160; ++v)
      for (unsigned u = 0; u < I.getWidth(); ++u) I[v][u] = 60;
    paintBand(I);
  };
  const auto poses = cylinderTrajectory(6);
  const Task geometry = parseTask(cylinderTask(), "inline", ".");
  const TrackerSeed seed = seedFromGeometry(geometry.scene[0], poses[0], geometry.camera.cam, 640, 480);
  const vpImagePoint on_limb = seed.lines[0][1];  // the lower end of the first limb: visible
  char near[160];
  std::snprintf(near, sizeof near, "{auto: true, near: [[%.1f, %.1f]]}", on_limb.get_u(), on_limb.get_v());
  for (const std::string &init : {std::string(near), std::string("{auto: true, roi: [200, 160, 480, 480]}")}) {
    TempDir dir;
    const std::string task = writeFile(dir / "task.yaml", cylinderTask(init));
    const auto truth = renderSequence(task, poses, dir / "seq", {}, edit);
    ASSERT_EQ(runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out")), kExitOk) << init;
    const Csv log = readCsv(dir / "out/log.csv");
    const auto summary = readJson(dir / "out/summary.json");
    const auto errors = compareToTruth(log, summary["feature_names"].get<std::vector<std::string>>(), truth, kPx);
    EXPECT_LT(errors.worst.at("rho1"), kRhoPx) << init << ": not the cylinder";
  }
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const auto truth = renderSequence(task, poses, dir / "seq", {}, edit);
  runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out"));
  const auto summary = readJson(dir / "out/summary.json");
  const auto errors = compareToTruth(readCsv(dir / "out/log.csv"), summary["feature_names"].get<std::vector<std::string>>(),
                                     truth, kPx);
  EXPECT_GT(errors.worst.at("rho1"), 20.0) << "plain auto should have taken the band (the test shows nothing)";
}

TEST(RunInit, NearPixelsTakeAnEdgeWithinTheReDetectionGateOnly) {
  // Only a bright band's edge at u = 520 in every frame: a `near:` pixel 20 px
  // from it takes it, one 32 px away finds nothing (it took the edge while the
  // first detection's gate was 40 px, not the documented redetect_gate_px, 25).
  const FrameEdit band_only = [](int, vpImage<unsigned char> &I) {
    I = 60;
    paintBand(I);
  };
  for (const auto &[u, found] : std::vector<std::pair<int, bool>>{{500, true}, {488, false}}) {
    TempDir dir;
    const std::string task = writeFile(
        dir / "task.yaml",
        std::string("name: near-gate\n") + kCamera +
            "scene:\n  - {type: line, point: [0, 0, 0], direction: [0, 1, 0], init: {auto: true, near: [[" +
            std::to_string(u) + ", 240]]}}\npose: {desired: [0, 0, 1, 0, 0, 0]}\ncontrol: {lambda: 0.5, dt: 0.04}\n"
            "tracker: {redetect_frames: 2}\n");
    renderSequence(task, cylinderTrajectory(4), dir / "seq", {}, band_only);
    const int status = runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out"));
    const auto summary = readJson(dir / "out/summary.json");
    if (found) {
      EXPECT_EQ(status, kExitOk) << summary["reason"];
      EXPECT_NEAR(summary["detected"][0]["lines"][0]["a"][0].get<double>(), 520, 2) << summary["detected"];
    } else {
      EXPECT_EQ(status, kExitTrackingLost);
      EXPECT_NE(summary["reason"].get<std::string>().find("no straight edge within 25 px of the near pixels"),
                std::string::npos)
          << summary["reason"];
    }
  }
}

TEST(RunLosses, ReDetectionRefusesEveryCandidateFarFromThePrediction) {
  // The cylinder is gone from frame 6 on; only the band is left. No frame may
  // be tracked on it: the run ends untracked (exit 3) after its budget.
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const FrameEdit edit = [](int k, vpImage<unsigned char> &I) {
    if (k >= 6) {
      I = 60;
      paintBand(I);
    }
  };
  renderSequence(task, cylinderTrajectory(12), dir / "seq", {}, edit);
  EXPECT_EQ(runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out")), kExitTrackingLost);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 12u);
  for (size_t k = 6; k < 12; ++k) EXPECT_EQ(log.at(k, "tracked"), 0) << "row " << k << " tracked on the band";
  const auto summary = readJson(dir / "out/summary.json");
  EXPECT_TRUE(summary["reinitialised_frames"].empty());
  EXPECT_NE(summary["reason"].get<std::string>().find("re-detection"), std::string::npos) << summary["reason"];
}

TEST(RunLosses, FrameNumbersWithFirstStepAndALoss) {
  // Files 100..139, every 2nd from 110: rows 0.. are files 110, 112, ...; the
  // loss at file 120 is row 5, the re-detection file 122, row 6.
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const FrameEdit blank = [](int k, vpImage<unsigned char> &I) {
    if (k == 20) I = 60;  // file 120
  };
  renderSequence(task, cylinderTrajectory(40), dir / "seq", {}, blank, 100);
  RunOptions o = runOptions(task, dir / "seq/frame.%04d.png", dir / "out");
  o.first = 110;
  o.step = 2;
  o.save_frames = 100;  // only row 0, plus the loss and the detections
  EXPECT_EQ(runRecorded(o), kExitOk);
  const auto summary = readJson(dir / "out/summary.json");
  ASSERT_EQ(summary["losses"].size(), 1u);
  EXPECT_EQ(summary["losses"][0]["frame"], 120);
  EXPECT_EQ(summary["losses"][0]["iteration"], 5);
  ASSERT_EQ(summary["reinitialised_frames"].size(), 1u);
  EXPECT_EQ(summary["reinitialised_frames"][0]["frame"], 122);
  EXPECT_EQ(summary["reinitialised_frames"][0]["iteration"], 6);
  EXPECT_EQ(summary["detected"][0]["frame"], 110);
  EXPECT_EQ(summary["detected"][0]["iteration"], 0);
  for (int frame : {110, 120, 122}) {  // the first frame, the loss, the re-detection
    char name[64];
    std::snprintf(name, sizeof name, "out/frames/frame.%04d.png", frame);
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
}

TEST(RunLosses, UnrecoveredLossExits3WithTheLogUpToIt) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  const FrameEdit vanish = [](int k, vpImage<unsigned char> &I) {
    if (k >= 6) I = 60;  // the edges vanish for good
  };
  renderSequence(task, cylinderTrajectory(15), dir / "seq", {}, vanish);
  const int status = runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out"));
  EXPECT_EQ(status, kExitTrackingLost);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 15u);  // 0..5 tracked, 6..14 lost: the sequence ends within the re-detection budget
  for (size_t k = 6; k < 15; ++k) EXPECT_EQ(log.at(k, "tracked"), 0) << k;
  const auto summary = readJson(dir / "out/summary.json");
  EXPECT_TRUE(summary["tracking_lost"].get<bool>());
  EXPECT_EQ(summary["lost_at"], 14);
  EXPECT_NE(summary["reason"].get<std::string>().find("the sequence ended before re-detection"), std::string::npos)
      << summary["reason"];
  EXPECT_EQ(summary["losses"].size(), 1u);  // one loss, however many frames it lasted
}

TEST(RunLosses, ReDetectionStopsAfterItsBudget) {
  TempDir dir;
  std::string yaml = cylinderTask("auto");
  yaml.replace(yaml.find("mask_size: 5}"), 13, "mask_size: 5, redetect_frames: 2}");
  const std::string task = writeFile(dir / "task.yaml", yaml);
  const FrameEdit vanish = [](int k, vpImage<unsigned char> &I) {
    if (k >= 6) I = 60;
  };
  renderSequence(task, cylinderTrajectory(15), dir / "seq", {}, vanish);
  EXPECT_EQ(runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out")), kExitTrackingLost);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 9u);  // 0..5 tracked, 6 lost, 7 and 8 the two failed re-detections
  const auto summary = readJson(dir / "out/summary.json");
  EXPECT_EQ(summary["lost_at"], 8);
  EXPECT_NE(summary["reason"].get<std::string>().find("not re-detected within 2 frames"), std::string::npos)
      << summary["reason"];
  // Each failed attempt says why, under the loss it follows.
  const auto &failures = summary["losses"].at(0)["redetection_failures"];
  ASSERT_EQ(failures.size(), 2u) << summary["losses"];
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(failures[k]["frame"], 7 + k);
    EXPECT_EQ(failures[k]["iteration"], 7 + k);
    EXPECT_NE(failures[k]["reason"].get<std::string>().find("re-detection failed"), std::string::npos) << failures[k];
  }
}

TEST(RunLosses, NothingToDetectInTheFirstFramesExits3) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", sphereTask("auto"));
  renderSequence(task, sphereTrajectory(5), dir / "seq", {}, [](int, vpImage<unsigned char> &I) { I = 60; });
  EXPECT_EQ(runRecorded(runOptions(task, dir / "seq/frame.%04d.png", dir / "out")), kExitTrackingLost);
  EXPECT_EQ(readCsv(dir / "out/log.csv").rows.size(), 5u);  // detection tried on every frame, within the budget
}

// --- outputs -------------------------------------------------------------------------

TEST(RunOutputs, SavedFramesVideoAndFrameRange) {
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", cylinderTask("auto"));
  renderSequence(task, cylinderTrajectory(20), dir / "seq", {}, {}, 100);  // frame.0100 .. frame.0119
  RunOptions o = runOptions(task, dir / "seq/frame.%04d.png", dir / "out");
  o.first = 104;
  o.last = 115;
  o.step = 2;
  o.save_frames = 3;
  o.video = dir / "out/run.avi";
  EXPECT_EQ(runRecorded(o), kExitOk);
  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 6u);  // 104, 106, ..., 114
  EXPECT_EQ(log.at(5, "iter"), 5);
  EXPECT_NEAR(log.at(5, "t"), 0.2, 1e-12);
  // Rows 0 and 3 (every 3rd) are frames 104 and 110: saved frames carry the file's number.
  for (int frame : {104, 110}) {
    char name[64];
    std::snprintf(name, sizeof name, "out/frames/frame.%04d.png", frame);
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "out/frames/frame.0106.png"));
  EXPECT_FALSE(fs::exists(dir / "out/frames/frame.0000.png"));
  ASSERT_TRUE(fs::exists(dir / "out/run.avi"));
  EXPECT_GT(fs::file_size(dir / "out/run.avi"), 1000u);
  const auto summary = readJson(dir / "out/summary.json");
  for (const char *stage : {"read", "track", "control"}) EXPECT_GT(summary["timing_us"][stage]["count"], 0) << stage;
}


// --- a square: four edge lines, matched to the desired ones ----------------------

namespace {

std::string squareTask(const std::string &init) {
  return std::string("name: run-square\n") + kCamera +
         "scene:\n  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2" +
         (init.empty() ? "" : ", init: " + init) +
         "}\n"
         "pose: {desired: [0, 0, 0.8, 0, 0, 20]}\n"
         "control: {lambda: 1.0, dt: 0.04, iterations: 100}\n"
         "tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}\n";
}

std::vector<vpHomogeneousMatrix> squareTrajectory(int frames) {
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < frames; ++k) poses.push_back(pose(0.03 - 0.0005 * k, -0.02, 0.9 - 0.002 * k, 6, -4, 30 - 0.2 * k));
  return poses;
}

void expectSquareAccuracy(const Outcome &o, size_t frames) {
  EXPECT_EQ(o.status, kExitOk);
  ASSERT_EQ(o.log.rows.size(), frames);
  for (const auto &row : o.log.rows) EXPECT_EQ(row[2], 1) << "frame " << row[0] << " not tracked";
  for (int k = 1; k <= 4; ++k) {
    EXPECT_LT(o.errors.worst.at("rho" + std::to_string(k)), kRhoPx) << "rho" << k << " (px)";
    EXPECT_LT(o.errors.worst.at("theta" + std::to_string(k)), kThetaDeg) << "theta" << k << " (deg)";
  }
}

}  // namespace

TEST(RunSequences, SquareFromItsCornersGivenInAnotherOrder) {
  // The corners start elsewhere and go the other way round than the
  // geometry's edges: the four tracked lines are matched to s_d once.
  TempDir dir;
  const auto poses = squareTrajectory(30);
  const Task task = parseTask(squareTask(""), "inline", ".");
  const auto corners = squareCorners(std::get<SquarePrimitive>(task.scene[0]));
  std::string init = "[";
  for (int k : {2, 1, 0, 3}) {
    vpColVector o(4, 1.0);
    for (int i = 0; i < 3; ++i) o[i] = corners[k][i];
    const vpColVector c = poses[0] * o;
    init += (init.size() > 1 ? ", [" : "[") + std::to_string(320 + 800 * c[0] / c[2]) + ", " +
            std::to_string(240 + 800 * c[1] / c[2]) + "]";
  }
  const Outcome o = runAndCompare(dir, squareTask(init + "]"), poses, RenderSettings{2.0, 0.0, 1});
  expectSquareAccuracy(o, poses.size());
  EXPECT_EQ(o.summary["detected"][0]["mode"], "points");
}

TEST(RunSequences, SquareDetectedAutomatically) {
  TempDir dir;
  const auto poses = squareTrajectory(30);
  const Outcome o = runAndCompare(dir, squareTask("auto"), poses, RenderSettings{2.0, 0.0, 1});
  expectSquareAccuracy(o, poses.size());
  EXPECT_EQ(o.summary["detected"][0]["mode"], "auto");
  EXPECT_EQ(o.summary["detected"][0]["corners"].size(), 4u);
}

}  // namespace
}  // namespace primservo
