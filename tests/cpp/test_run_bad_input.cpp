// Every bad input of `primservo run` exits 2 with one line naming the file or
// the key (issue 4, point 4), through the executable as a user calls it:
// a pattern matching no file, a missing frame in the middle (fails unless
// --skip-missing), an unreadable or truncated image, an image of another size
// than the camera's, a camera XML without the named camera, init points
// outside the image, fewer than five ellipse points, a point in the scene, a square without its four corners.

#include "test_run_support.h"

#include <visp3/core/vpXmlParserCamera.h>

#include "Cli.h"

namespace primservo {
namespace {

using namespace primservo::testing;

/// A clean rendered cylinder sequence of 10 frames (frame.0000 .. frame.0009) and its task.
struct Fixture {
  TempDir dir;
  std::string task;
  Fixture(const std::string &task_yaml = cylinderTask("auto")) {
    task = writeFile(dir / "task.yaml", task_yaml);
    renderSequence(writeFile(dir / "render.yaml", cylinderTask()), cylinderTrajectory(10), dir / "seq");
  }
  Process run(const std::string &extra = "", const std::string &task_path = "") const {
    return runPrimservo("run " + (task_path.empty() ? task : task_path) + " --images " + (dir / "seq/frame.%04d.png") +
                            " --out " + (dir / "out") + " --quiet " + extra,
                        dir / "stderr.txt");
  }
};

/// Exit 2, a single line, naming `what`, and no trace.
void expectBadInput(const Process &p, const std::string &what) {
  EXPECT_EQ(p.status, kExitBadInput) << p.err;
  EXPECT_EQ(lineCount(p.err), 1) << p.err;
  EXPECT_NE(p.err.find(what), std::string::npos) << "expected '" << what << "' in: " << p.err;
  EXPECT_EQ(p.err.find("terminate"), std::string::npos) << p.err;
}

TEST(RunBadInput, CleanSequenceSucceeds) {
  Fixture f;
  const Process p = f.run();
  EXPECT_EQ(p.status, kExitOk) << p.err;
  EXPECT_EQ(readCsv(f.dir / "out/log.csv").rows.size(), 10u);
}

TEST(RunBadInput, PatternMatchingNoFile) {
  Fixture f;
  const Process p = runPrimservo("run " + f.task + " --images " + (f.dir / "seq/img.%04d.png") + " --out " +
                                     (f.dir / "out") + " -q",
                                 f.dir / "err.txt");
  expectBadInput(p, "img.%04d.png");
  expectBadInput(p, "matches no file");
}

TEST(RunBadInput, PatternInAMissingFolder) {
  Fixture f;
  expectBadInput(runPrimservo("run " + f.task + " --images " + (f.dir / "nowhere/frame.%04d.png") + " --out " +
                                  (f.dir / "out") + " -q",
                              f.dir / "err.txt"),
                 "no such folder");
}

TEST(RunBadInput, MissingFrameInTheMiddleFailsBeforeProcessing) {
  Fixture f;
  fs::remove(f.dir / "seq/frame.0005.png");
  const Process p = f.run();
  expectBadInput(p, "frame.0005.png");
  expectBadInput(p, "--skip-missing");
  EXPECT_FALSE(fs::exists(f.dir / "out/log.csv"));  // nothing was processed
}

TEST(RunBadInput, MissingFrameSkippedOnRequestWithAWarning) {
  Fixture f;
  fs::remove(f.dir / "seq/frame.0005.png");
  const Process p = f.run("--skip-missing");
  EXPECT_EQ(p.status, kExitOk) << p.err;
  EXPECT_NE(p.err.find("frame.0005.png: missing frame skipped"), std::string::npos) << p.err;
  const Csv log = readCsv(f.dir / "out/log.csv");
  ASSERT_EQ(log.rows.size(), 9u);
  EXPECT_EQ(log.at(5, "iter"), 6);  // the row keeps the frame's place in time
  const auto missing = readJson(f.dir / "out/summary.json")["missing_frames"];
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0]["frame"], 5);  // the file's number; a missing frame has no log row
  EXPECT_TRUE(missing[0]["iteration"].is_null());
}

TEST(RunBadInput, TruncatedImage) {
  Fixture f;
  const std::string frame = f.dir / "seq/frame.0003.png";
  fs::resize_file(frame, fs::file_size(frame) / 2);
  const Process p = f.run();
  expectBadInput(p, "frame.0003.png");
  // The log is complete up to the unreadable frame.
  EXPECT_EQ(readCsv(f.dir / "out/log.csv").rows.size(), 3u);
}

TEST(RunBadInput, NotAnImage) {
  Fixture f;
  writeFile(f.dir / "seq/frame.0002.png", "this is not a PNG file\n");
  expectBadInput(f.run(), "frame.0002.png");
}

TEST(RunBadInput, ImageSizeDiffersFromTheCamera) {
  std::string yaml = cylinderTask("auto");
  yaml.replace(yaml.find("width: 640, height: 480"), 23, "width: 800, height: 600");
  Fixture f(yaml);
  const Process p = f.run();
  expectBadInput(p, "frame.0000.png");
  expectBadInput(p, "640x480");
  expectBadInput(p, "800x600");
}

TEST(RunBadInput, CameraXmlWithoutTheNamedCamera) {
  Fixture f;
  vpXmlParserCamera parser;
  ASSERT_EQ(parser.save(vpCameraParameters(800, 800, 320, 240), f.dir / "cam.xml", "Basler", 640, 480),
            vpXmlParserCamera::SEQUENCE_OK);
  std::string yaml = cylinderTask("auto");
  const std::string inline_camera = "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}";
  yaml.replace(yaml.find(inline_camera), inline_camera.size(),
               "camera: {xml: cam.xml, name: Flea, width: 640, height: 480}");
  const Process p = f.run("", writeFile(f.dir / "xml_task.yaml", yaml));
  expectBadInput(p, "camera.name");
  expectBadInput(p, "Flea");

  // The same file with the right name runs.
  yaml.replace(yaml.find("Flea"), 4, "Basler");
  EXPECT_EQ(f.run("", writeFile(f.dir / "xml_task_ok.yaml", yaml)).status, kExitOk);
}

TEST(RunBadInput, InitPointsOutsideTheImage) {
  Fixture f(cylinderTask("[[350, 40], [300, 440], [700, 40], [360, 440]]"));
  const Process p = f.run();
  expectBadInput(p, "scene[0].init");
  expectBadInput(p, "(700, 40)");
}

TEST(RunBadInput, FewerThanFiveEllipsePoints) {
  Fixture f(sphereTask("[[300, 200], [340, 200], [320, 180], [320, 220]]"));
  const Process p = f.run();
  expectBadInput(p, "scene[0].init");
  expectBadInput(p, "at least 5");
}

TEST(RunBadInput, PointTakesOneInitPoint) {
  // A point is tracked as a dot (vpDot2) started from its centre: one pixel, not two.
  Fixture f(std::string("name: pt\n") + kCamera +
            "scene:\n  - {type: point, position: [0, 0, 0], init: [[320, 240], [330, 240]]}\n"
            "pose: {desired: [0, 0, 1, 0, 0, 0]}\n");
  expectBadInput(f.run(), "scene[0].init");
}

TEST(RunBadInput, SquareTakesItsFourCorners) {
  Fixture f(std::string("name: sq\n") + kCamera +
            "scene:\n  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.1,"
            " init: [[100, 100], [200, 100], [200, 200]]}\n"
            "pose: {desired: [0, 0, 1, 0, 0, 0]}\n");
  expectBadInput(f.run(), "scene[0].init");
}

TEST(RunBadInput, MissingOrUnreadableVideoFile) {
  Fixture f;
  auto video = [&](const std::string &file) {
    return runPrimservo("run " + f.task + " --images " + file + " --out " + (f.dir / "out") + " -q", f.dir / "err.txt");
  };
  expectBadInput(video(f.dir / "none.mp4"), "none.mp4");
  expectBadInput(video(writeFile(f.dir / "garbage.avi", "not a video")), "garbage.avi");
}

TEST(RunBadInput, FirstFrameAfterTheLast) {
  Fixture f;
  expectBadInput(f.run("--first 8 --last 3"), "--last");
}

}  // namespace
}  // namespace primservo
