// Task files: what loads, and the one-line errors that name the key.
#include <gtest/gtest.h>

#include "Task.h"

using namespace primservo;

namespace {

const char *kCamera = "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}\n";

std::string withScene(const std::string &scene, const std::string &rest = "pose: {desired: [0, 0, 1, 0, 0, 0]}\n") {
  return std::string(kCamera) + "scene:\n" + scene + rest;
}

/// The key named by the error parseTask throws on `yaml`.
std::string errorKey(const std::string &yaml, std::string *message = nullptr) {
  try {
    parseTask(yaml, "task.yaml", ".");
  } catch (const ConfigError &error) {
    if (message) *message = error.what();
    return error.key();
  }
  return "<no error>";
}

}  // namespace

TEST(TaskFile, LoadsTheShippedCylinderTask) {
  const Task task = loadTask(std::string(PRIMSERVO_SOURCE_DIR) + "/data/tasks/cylinder.yaml");
  EXPECT_EQ(task.name, "cylinder-fig2");
  ASSERT_EQ(task.scene.size(), 1u);
  const auto &cylinder = std::get<CylinderPrimitive>(task.scene[0]);
  EXPECT_DOUBLE_EQ(cylinder.radius, 0.04);
  ASSERT_TRUE(task.cdMo);
  EXPECT_DOUBLE_EQ((*task.cdMo)[2][3], 1.0);
  ASSERT_EQ(task.secondary.size(), 2u);
  EXPECT_EQ(task.secondary[0].from, 200);
  EXPECT_EQ(task.secondary[0].to, 380);
  EXPECT_DOUBLE_EQ(task.secondary[1].velocity, -0.05);
  EXPECT_DOUBLE_EQ(task.camera.cam.get_px(), 800);
}

TEST(TaskFile, PosesAreMetresAndDegrees) {
  const vpHomogeneousMatrix M = poseFromVector({0.1, 0.2, 0.3, 0, 0, 90});
  EXPECT_DOUBLE_EQ(M[0][3], 0.1);
  EXPECT_NEAR(M[0][0], 0.0, 1e-12);  // 90° about z
  EXPECT_NEAR(M[1][0], 1.0, 1e-12);
}

TEST(TaskFile, MissingKeyIsNamed) {
  EXPECT_EQ(errorKey(std::string(kCamera) + "pose: {desired: [0, 0, 1, 0, 0, 0]}\n"), "scene");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0]}\n")), "scene[0].radius");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n", "")), "pose.desired");
}

TEST(TaskFile, WrongTypeIsNamed) {
  std::string message;
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: big}\n"), &message), "scene[0].radius");
  EXPECT_NE(message.find("wrong type"), std::string::npos) << message;
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0], radius: 0.02}\n")), "scene[0].center");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n",
                               "pose: {desired: [0, 0, 1, 0, 0, 0]}\ncontrol: {iterations: many}\n")),
            "control.iterations");
}

TEST(TaskFile, NegativeRadiusIsRejected) {
  std::string message;
  EXPECT_EQ(errorKey(withScene("  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: -0.04}\n"), &message),
            "scene[0].radius");
  EXPECT_NE(message.find("positive"), std::string::npos) << message;
}

TEST(TaskFile, CameraInsideTheCylinderIsRejected) {
  std::string message;
  EXPECT_EQ(errorKey(withScene("  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 2.0}\n"), &message),
            "pose.desired");
  EXPECT_NE(message.find("inside the cylinder"), std::string::npos) << message;
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n",
                               "pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0, 0, 0.01, 0, 0, 0]}\n")),
            "pose.initial");
}

TEST(TaskFile, UnknownPrimitiveAndKeysAreRejected) {
  std::string message;
  EXPECT_EQ(errorKey(withScene("  - {type: torus, radius: 0.1}\n"), &message), "scene[0].type");
  EXPECT_NE(message.find("torus"), std::string::npos);
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.02, colour: red}\n")),
            "scene[0].colour");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n",
                               "pose: {desired: [0, 0, 1, 0, 0, 0]}\ncontrl: {}\n")),
            "contrl");
}

TEST(TaskFile, SecondaryScheduleIsChecked) {
  const std::string sphere = "  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n";
  const std::string pose = "pose: {desired: [0, 0, 1, 0, 0, 0]}\n";
  EXPECT_EQ(errorKey(withScene(sphere, pose + "secondary:\n  - {axis: vq, velocity: 0.1, from: 0, to: 10}\n")),
            "secondary[0].axis");
  EXPECT_EQ(errorKey(withScene(sphere, pose + "secondary:\n  - {axis: wx, velocity: 0.1, from: 10, to: 5}\n")),
            "secondary[0].to");
}

TEST(TaskFile, InitPointsAreCounted) {
  EXPECT_EQ(errorKey(withScene("  - {type: ellipse, init: [[1, 2], [3, 4], [5, 6], [7, 8]]}\n",
                               "desired_features: [0, 0, 0.01, 0, 0.01]\ndesired_depth: 0.5\n")),
            "scene[0].init");
  EXPECT_EQ(errorKey(withScene("  - {type: line, init: [[1, 2]]}\n", "desired_features: [0, 0]\ndesired_depth: 1\n")),
            "scene[0].init");
}

TEST(TaskFile, InvalidYamlIsOneMessage) {
  std::string message;
  EXPECT_EQ(errorKey("camera: {px: 800\nscene: [", &message), "");
  EXPECT_NE(message.find("not valid YAML"), std::string::npos);
}

TEST(TaskFile, CameraXmlWithoutTheNamedCameraIsRejected) {
  const std::string xml = ::testing::TempDir() + "cam.xml";
  std::ofstream(xml) << "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n    <name>Other</name>\n"
                        "    <image_width>640</image_width>\n    <image_height>480</image_height>\n"
                        "    <model>\n      <type>perspectiveProjWithoutDistortion</type>\n"
                        "      <px>800</px>\n      <py>800</py>\n      <u0>320</u0>\n      <v0>240</v0>\n"
                        "    </model>\n  </camera>\n</root>\n";
  const std::string scene = "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02}\npose: {desired: [0, 0, 1, 0, 0, 0]}\n";
  std::string message;
  try {
    parseTask("camera: {xml: " + xml + ", name: Camera, width: 640, height: 480}\n" + scene, "t.yaml", ".");
    FAIL() << "expected an error";
  } catch (const ConfigError &error) {
    EXPECT_EQ(error.key(), "camera.name");
  }
  const Task task = parseTask("camera: {xml: " + xml + ", name: Other, width: 640, height: 480}\n" + scene, "t.yaml", ".");
  EXPECT_DOUBLE_EQ(task.camera.cam.get_px(), 800);
}

TEST(TaskFile, RenderOverridesPerturbTheWorldKeyByKey) {
  const Task task = parseTask(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                                        "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\n"
                                        "render: {camera: {px: 840}, scene: [{radius: 0.02}]}\n"),
                              "t.yaml", ".");
  ASSERT_TRUE(task.render.camera);
  EXPECT_DOUBLE_EQ(task.render.camera->cam.get_px(), 840);
  EXPECT_DOUBLE_EQ(task.render.camera->cam.get_py(), 800);  // the other keys are the task camera's
  EXPECT_DOUBLE_EQ(task.render.camera->cam.get_u0(), 320);
  ASSERT_EQ(task.render.scene.size(), 1u);
  EXPECT_DOUBLE_EQ(std::get<SpherePrimitive>(task.render.scene[0]).radius, 0.02);
  EXPECT_DOUBLE_EQ(std::get<SpherePrimitive>(task.scene[0]).radius, 0.018);  // the controller's model is kept
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                               "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\nrender: {scene: [{radius: -1}]}\n")),
            "render.scene[0].radius");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                               "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\nrender: {scene: [{}, {}]}\n")),
            "render.scene");
}

TEST(TaskFile, TargetMotionKeys) {
  const Task task = parseTask(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                                        "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\n"
                                        "control: {target_motion: {alpha: 0.4, beta: 0.05}}\n"
                                        "target: {velocity: [0.01, 0, 0], angular_velocity: [0, 0, 90], from: 5}\n"),
                              "t.yaml", ".");
  ASSERT_TRUE(task.control.target_motion);
  EXPECT_DOUBLE_EQ(task.control.target_motion->alpha, 0.4);
  ASSERT_TRUE(task.target);
  EXPECT_EQ(task.target->from, 5);
  const vpHomogeneousMatrix wMo = task.target->wMo(1.0);  // 1 s: 1 cm along x, 90° about z
  EXPECT_NEAR(wMo[0][3], 0.01, 1e-12);
  EXPECT_NEAR(wMo[1][0], 1.0, 1e-12);
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                               "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\ncontrol: {target_motion: {alpha: 2}}\n")),
            "control.target_motion.alpha");
  EXPECT_EQ(errorKey(withScene("  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n",
                               "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\ntarget: {speed: 1}\n")),
            "target.speed");
}

TEST(TaskFile, AdaptiveLambdaIsReadAndChecked) {
  const std::string base = "camera: {px: 800, py: 800, u0: 320, v0: 240}\nscene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02}\npose: {desired: [0, 0, 0.5, 0, 0, 0]}\n";
  const Task task = parseTask(base + "control: {lambda: {zero: 4, infinity: 0.4, slope: 30}}\n", "t.yaml", ".");
  ASSERT_TRUE(task.control.adaptive_lambda.has_value());
  EXPECT_EQ((*task.control.adaptive_lambda)[0], 4);
  EXPECT_EQ((*task.control.adaptive_lambda)[1], 0.4);
  EXPECT_EQ((*task.control.adaptive_lambda)[2], 30);
  try {
    parseTask(base + "control: {lambda: {zero: 0.4, infinity: 4, slope: 30}}\n", "t.yaml", ".");
    FAIL() << "a gain at infinity above the gain at zero must be refused";
  } catch (const ConfigError &e) {
    EXPECT_EQ(e.key(), "control.lambda.infinity");
  }
  try {
    parseTask(base + "control: {lambda: {zero: 4, infinity: 0.4}}\n", "t.yaml", ".");
    FAIL() << "a missing slope must be refused";
  } catch (const ConfigError &e) {
    EXPECT_EQ(e.key(), "control.lambda.slope");
  }
}

TEST(TaskFile, InitNearAndRoiAreReadAndChecked) {
  const std::string head = "camera: {px: 800, py: 800, u0: 320, v0: 240}\nscene:\n  - {type: line, init: ";
  const std::string tail = "}\ndesired_features: [0.1, 30]\ndesired_depth: 1\n";
  const Task task = parseTask(head + "{auto: true, near: [[10, 20], [30, 40]], roi: [0, 0, 100, 200]}" + tail, "t.yaml", ".");
  const auto &init = *std::get<LinePrimitive>(task.scene[0]).init;
  EXPECT_TRUE(init.automatic());
  ASSERT_EQ(init.near.size(), 2u);
  EXPECT_EQ(init.near[1][0], 30);
  ASSERT_TRUE(init.roi.has_value());
  EXPECT_EQ((*init.roi)[3], 200);
  for (const auto &[bad, key] : std::vector<std::pair<std::string, std::string>>{
           {"{auto: true, roi: [100, 0, 0, 200]}", "scene[0].init.roi"},
           {"{auto: false, near: [[1, 2]]}", "scene[0].init.auto"},
           {"{auto: true, near: [[1, 2, 3]]}", "scene[0].init.near"},
           {"{auto: true, nearby: [[1, 2]]}", "scene[0].init.nearby"}}) {
    try {
      parseTask(head + bad + tail, "t.yaml", ".");
      ADD_FAILURE() << bad << " must be refused";
    } catch (const ConfigError &e) {
      EXPECT_EQ(e.key().rfind(key, 0), 0u) << bad << ": " << e.what();
    }
  }
}
