// Task files that fuzzing got through (issue 9, points 1, 3, 6-10), each now
// exit 2 with one line naming the file and the key, nothing on stdout, and
// never a signal; and the units of secondary rotation velocities.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "Subprocess.h"
#include "LinkageCommand.h"
#include "Task.h"

using namespace primservo::testing;

namespace {

const std::string kCam = "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}\n";
const std::string kCylinder = "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04}\n";
const std::string kSphere = "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n";
const std::string kPose = "pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0.02, 0, 1.1, 0, 0, 0]}\n";
const std::string kBase = kCam + kCylinder + kPose;

struct Case {
  const char *name;
  std::string yaml;
  const char *key;  ///< expected in the one-line message
};

std::string longList(size_t n) {
  std::string list = "[0";
  for (size_t i = 1; i < n; ++i) list += ",0";
  return list + "]";
}

void expectRejected(const Case &c, const std::string &command = "linkage") {
  const std::string path = writeTask(std::string("hardening_") + c.name, c.yaml);
  const auto r = runPrimservo(command + " " + path + (command == "linkage" ? " --json" : ""));
  EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << c.name << ": " << r.err;
  EXPECT_NE(r.err.find(c.key), std::string::npos) << c.name << ": expected '" << c.key << "' in " << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << c.name << ": the file is not named: " << r.err;
  EXPECT_TRUE(r.out.empty()) << c.name << " wrote to stdout: " << r.out;
}

}  // namespace

TEST(TaskFileHardening, NonFiniteAndAbsurdControlNumbersAreRefused) {
  const std::string sec = "secondary:\n  - {axis: vx, velocity: VALUE, from: 0, to: 10}\n";
  auto secondary = [&](const std::string &value) { return kBase + sec.substr(0, sec.find("VALUE")) + value + sec.substr(sec.find("VALUE") + 5); };
  for (const Case &c : {Case{"sec_nan", secondary(".nan"), "secondary[0].velocity"},
                        Case{"sec_huge", secondary("1e300"), "secondary[0].velocity"},
                        Case{"gamma_nan", kBase + "control: {target_motion: {gamma: .nan}}\n", "control.target_motion.gamma"},
                        Case{"w_nan", kBase + "control: {W: [[1, 0, 0, 0, 0, .nan]]}\n", "control.W[0]"},
                        Case{"lambda_huge", kBase + "control: {lambda: 1e300}\n", "control.lambda"},
                        Case{"dt_inf", kBase + "control: {dt: .inf}\n", "control.dt"},
                        Case{"max_velocity_zero", kBase + "control: {max_velocity: [0, 10]}\n", "control.max_velocity"},
                        Case{"target_nan", kBase + "target: {velocity: [0, .nan, 0]}\n", "target.velocity"}})
    expectRejected(c, "simulate --out " + ::testing::TempDir() + "never_written");
}

TEST(TaskFileHardening, DegenerateGeometryIsRefusedBeforeAnySvd) {
  // A radius of 1e-300 once aborted inside GSL's SVD (signal 6).
  for (const Case &c :
       {Case{"radius_tiny", kCam + "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 1e-300}\n" + kPose,
             "scene[0].radius"},
        Case{"radius_subpixel", kCam + "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 1e-5}\n" + kPose,
             "pose.desired"},
        Case{"sphere_subpixel", kCam + "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 1e-6}\n" + kPose, "pose.desired"},
        Case{"square_edge_on", kCam + "scene:\n  - {type: square, center: [0, 0, 0], normal: [1, 0, 0], side: 0.1}\n" + kPose,
             "pose.desired"},
        Case{"theta_huge", kCam + kSphere + "pose: {desired: [0, 0, 1, 1e300, 0, 0]}\n", "pose.desired"}}) {
    expectRejected(c);
    expectRejected(c, "simulate --out " + ::testing::TempDir() + "never_written");
  }
}

TEST(TaskFileHardening, DesiredFeaturesHaveRanges) {
  const std::string sphere_image = kCam + kSphere + "desired_depth: 0.5\n";
  const std::string line = kCam + "scene:\n  - {type: line, init: [[10, 10], [100, 100]]}\ndesired_depth: 1\n";
  for (const Case &c : {Case{"mu_zero", sphere_image + "desired_features: [0, 0, 0]\n", "desired_features"},
                        Case{"mu_180", sphere_image + "desired_features: [0, 0, 180]\n", "desired_features"},
                        Case{"theta_1e300", line + "desired_features: [0.1, 1e300]\n", "desired_features"},
                        Case{"xc_far", sphere_image + "desired_features: [100, 0, 0.001]\n", "desired_features"}})
    expectRejected(c);
}

TEST(TaskFileHardening, RenderSettingsHaveRanges) {
  // blur 1e4 took 20 s a frame, noise .inf gave salt and pepper that was "tracked".
  for (const Case &c : {Case{"blur_huge", kBase + "render: {blur_sigma: 1e4}\n", "render.blur_sigma"},
                        Case{"blur_inf", kBase + "render: {blur_sigma: .inf}\n", "render.blur_sigma"},
                        Case{"noise_inf", kBase + "render: {noise_sigma: .inf}\n", "render.noise_sigma"},
                        Case{"background_nan", kBase + "render: {background: .nan}\n", "render.background"},
                        Case{"gradient_nan", kBase + "render: {light_gradient: .nan}\n", "render.light_gradient"},
                        Case{"seed_negative", kBase + "render: {seed: -3}\n", "render.seed"}})
    expectRejected(c, "simulate --out " + ::testing::TempDir() + "never_written");
}

TEST(TaskFileHardening, CameraNumbersHaveRanges) {
  for (const Case &c :
       {Case{"kdu_inf", "camera: {px: 800, py: 800, u0: 320, v0: 240, kdu: .inf}\n" + kCylinder + kPose, "camera.kdu"},
        Case{"px_tiny", "camera: {px: 1e-300, py: 800, u0: 320, v0: 240}\n" + kCylinder + kPose, "camera.px"},
        Case{"huge_camera", "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 32768}\n" + kCylinder + kPose,
             "camera.width"}})
    expectRejected(c);
}

TEST(TaskFileHardening, YamlThatWouldBeSilentlyMisreadIsRefused) {
  for (const Case &c :
       {Case{"duplicate_radius", kCam + "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02, radius: 0.5}\n" + kPose,
             "scene[0].radius: duplicate key"},
        Case{"duplicate_pose", kBase + kPose, "pose: duplicate key"},
        Case{"two_documents", kBase + "---\nname: second\n", "2 YAML documents"},
        Case{"custom_tag", kBase + "name: !python/object foo\n", "custom YAML tag"},
        Case{"list_key", kBase + "control: {[a, b]: 1}\n", "control: a key must be a plain name"},
        Case{"map_key", kBase + "{x: 1}: 2\n", "a key must be a plain name"},
        Case{"bad_utf8_name", kBase + "name: \"caf\xe9\"\n", "name: the value is not valid UTF-8"},
        Case{"huge_list", kBase + "desired_features: " + longList(20000) + "\n", "desired_features: a list of 20000"},
        Case{"huge_file", kBase + "desired_features: " + longList(1000000) + "\n", "bytes"}})
    expectRejected(c);
}

TEST(TaskFileHardening, AControlCharacterInAKeyIsShownEscaped) {
  const std::string path = writeTask("hardening_bell", kBase + "rend\ber: {}\n");
  const auto r = runPrimservo("linkage " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("rend\\x08er"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\b'), std::string::npos) << r.err;
}

namespace {

std::string cameraXml(const std::string &px, const std::string &py) {
  return "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n    <name>Camera</name>\n    <image_width>640</image_width>\n"
         "    <image_height>480</image_height>\n    <model>\n      <type>perspectiveProjWithoutDistortion</type>\n"
         "      <px>" + px + "</px>\n      <py>" + py + "</py>\n      <u0>320</u0>\n      <v0>240</v0>\n"
         "    </model>\n  </camera>\n</root>\n";
}

}  // namespace

TEST(TaskFileHardening, CameraXmlNamesTheBadParameter) {
  const std::string task = "camera: {xml: hardening_cam.xml, width: 640, height: 480}\n" + kCylinder + kPose;
  std::ofstream(::testing::TempDir() + "hardening_cam.xml") << cameraXml("800", "1e-300");
  const Case py{"xml_py", task, "py = 1e-300"};
  expectRejected(py);
  std::ofstream(::testing::TempDir() + "hardening_cam.xml") << cameraXml("0", "800");
  expectRejected({"xml_px", task, "px = 0"});
  expectRejected({"xml_px_key", task, "camera.xml"});
}

TEST(TaskFileHardening, StdoutHoldsOnlyTheResultWithAnXmlCamera) {
  // ViSP's parser printed "Found camera with name" there: linkage --json was not JSON.
  std::ofstream(::testing::TempDir() + "hardening_good_cam.xml") << cameraXml("800", "800");
  const std::string path = writeTask("hardening_xml_ok", "camera: {xml: hardening_good_cam.xml, width: 640, height: 480}\n" +
                                                              kCylinder + kPose);
  const auto r = runPrimservo("linkage " + path + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lineCount(r.out), 1u) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["rank"], 4);
}

TEST(TaskFileHardening, CommandLineErrorsAreOneLine) {
  for (const std::string args : {"simulate", "fly", "run task.yaml", "linkage a.yaml --bogus"}) {
    const auto r = runPrimservo(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(lineCount(r.err), 1u) << args << ": " << r.err;
  }
}

TEST(TaskFileHardening, SecondaryRotationVelocitiesAreDegreesPerSecond) {
  const primservo::Task task = primservo::parseTask(
      kCam + kCylinder + kPose + "secondary:\n  - {axis: wy, velocity: 9, from: 0, to: 10}\n"
                                 "  - {axis: vy, velocity: 0.05, from: 10, to: 20}\n",
      "task.yaml", ".");
  ASSERT_EQ(task.secondary.size(), 2u);
  EXPECT_DOUBLE_EQ(task.secondary[0].velocity, 9 * M_PI / 180);
  EXPECT_DOUBLE_EQ(task.secondary[1].velocity, 0.05);  // m/s unchanged
  // Beyond control.max_velocity (90 deg/s by default) it is refused.
  EXPECT_THROW(primservo::parseTask(kBase + "secondary:\n  - {axis: wy, velocity: 100, from: 0, to: 10}\n", "t.yaml", "."),
               primservo::ConfigError);
}

TEST(TaskFileHardening, ANonFiniteInteractionMatrixNamesTheFileAndTheKey) {
  // "the interaction matrix is not finite" once named neither.
  const primservo::Task task = primservo::parseTask(kBase, "some/task.yaml", ".");
  vpMatrix L(4, 6, 0.0);
  L[1][2] = NAN;
  try {
    primservo::analyseTaskLinkage(task, L);
    FAIL() << "no error";
  } catch (const primservo::ConfigError &error) {
    EXPECT_EQ(error.key(), "pose.desired");
    EXPECT_NE(std::string(error.what()).find("some/task.yaml"), std::string::npos) << error.what();
  }
}

TEST(TaskFileHardening, WhatViSpPrintsThroughCStdioStaysOffStdout) {
  // Found by scripts/fuzz.py: ViSP printed "Degenerate case: the image of the
  // straight line is a point!" with printf before the error, on stdout.
  const Case c{"square_touching",
               kCam + "scene:\n  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2}\n"
                      "pose: {desired: [0, 0, 8.0e-05, 0, 0, 20], initial: [0, 0, 1, 0, 0, 20]}\n",
               "scene[0]"};
  expectRejected(c);
  expectRejected(c, "simulate --out " + ::testing::TempDir() + "never_written");
}
