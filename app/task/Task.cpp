#include "Task.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "TaskSections.h"
#include "TaskYaml.h"

namespace primservo {
namespace {

/// `base` with the keys of `overrides` replaced or added (render.camera, render.scene[k]).
YAML::Node merged(const YAML::Node &base, const YAML::Node &overrides) {
  YAML::Node result = YAML::Clone(base);
  for (const auto &entry : overrides) result[entry.first.Scalar()] = YAML::Clone(entry.second);
  return result;
}

/// The renderer's camera and scene where the task file perturbs them
/// (render.camera, render.scene[k]: key by key over camera and scene[k]), so
/// that the controller's model and the simulated world can differ.
void readRenderOverrides(const YAML::Node &root, Task &task, const std::string &base_dir) {
  const YAML::Node render = root["render"];
  if (!render.IsDefined() || !render.IsMap()) return;
  if (render["camera"].IsDefined()) {
    if (!render["camera"].IsMap()) throw ConfigError(task.source, "render.camera", "expected a map of camera keys");
    task.render.camera = readCamera(Reader(merged(root["camera"], render["camera"]), "render.camera", task.source), base_dir);
  }
  if (render["scene"].IsDefined()) {
    const YAML::Node overrides = render["scene"];
    if (!overrides.IsSequence() || overrides.size() != task.scene.size())
      throw ConfigError(task.source, "render.scene",
                        "expected a list of " + std::to_string(task.scene.size()) + " maps, one per primitive of scene");
    task.render.scene.clear();
    for (size_t k = 0; k < overrides.size(); ++k) {
      const std::string key = "render.scene[" + std::to_string(k) + "]";
      if (!overrides[k].IsMap() && !overrides[k].IsNull()) throw ConfigError(task.source, key, "expected a map");
      const YAML::Node node = overrides[k].IsNull() ? root["scene"][k] : merged(root["scene"][k], overrides[k]);
      task.render.scene.push_back(readPrimitive(Reader(node, key, task.source)));
    }
  }
}

double distanceToLine(const vpColVector &p, const Vec3 &point, const Vec3 &axis) {
  vpColVector d(3);
  for (int i = 0; i < 3; ++i) d[i] = p[i] - point[i];
  double along = 0;
  for (int i = 0; i < 3; ++i) along += d[i] * axis[i];
  for (int i = 0; i < 3; ++i) d[i] -= along * axis[i];
  return d.frobeniusNorm();
}

vpColVector inCamera(const vpHomogeneousMatrix &cMo, const Vec3 &p) {
  vpColVector o(4, 1.0);
  for (int i = 0; i < 3; ++i) o[i] = p[i];
  return cMo * o;
}

/// The camera must see every primitive from outside it and in front of it, at
/// least a pixel wide and not edge-on, and must not lie on a line (its image
/// would be a point): degenerate geometry is refused here, before any SVD.
/// `scene_key` names the list checked ("scene" or "render.scene"), `pose_key` the pose.
void checkVisible(const Task &task, const std::vector<Primitive> &scene, const vpHomogeneousMatrix &cMo,
                  const std::string &pose_key, const std::string &scene_key) {
  const vpColVector camera_in_object = cMo.inverse().getTranslationVector();
  const double px = std::min(task.camera.cam.get_px(), task.camera.cam.get_py());
  auto distanceTo = [&](const Vec3 &p) {
    vpColVector d(3);
    for (int i = 0; i < 3; ++i) d[i] = camera_in_object[i] - p[i];
    return d.frobeniusNorm();
  };
  for (size_t k = 0; k < scene.size(); ++k) {
    const std::string where = scene_key + "[" + std::to_string(k) + "]";
    auto fail = [&](const std::string &what) { throw ConfigError(task.source, pose_key, what + " (" + where + ")"); };
    auto inFront = [&](const Vec3 &p) { return inCamera(cMo, p)[2] > 1e-6; };
    auto atLeastAPixel = [&](double size, double distance, const char *what) {
      if (px * size / distance < 1.0) {
        std::ostringstream text;
        text << "the " << what << " would be less than a pixel wide in the image (" << size << " m seen from "
             << distance << " m)";
        fail(text.str());
      }
    };
    if (const auto *c = std::get_if<CylinderPrimitive>(&scene[k])) {
      const double distance = distanceToLine(camera_in_object, c->point, c->axis);
      if (distance <= c->radius * 1.0001) fail("the camera is inside the cylinder");
      if (!inFront(c->point)) fail("the camera looks away from the cylinder");
      atLeastAPixel(2 * c->radius, distance, "cylinder");
    } else if (const auto *s = std::get_if<SpherePrimitive>(&scene[k])) {
      const double distance = distanceTo(s->center);
      if (distance <= s->radius * 1.0001) fail("the camera is inside the sphere");
      if (!inFront(s->center)) fail("the camera looks away from the sphere");
      atLeastAPixel(2 * s->radius, distance, "sphere");
    } else if (const auto *q = std::get_if<SquarePrimitive>(&scene[k])) {
      for (const auto &corner : squareCorners(*q))
        if (!inFront(corner)) fail("a corner is behind the camera: the camera does not see all of the square");
      const double distance = distanceTo(q->center);
      double facing = 0;  // cosine between the normal and the line of sight
      for (int i = 0; i < 3; ++i) facing += q->normal[i] * (camera_in_object[i] - q->center[i]) / distance;
      if (std::fabs(facing) < 0.02) fail("the camera sees the square edge-on (within 1 degree)");
      atLeastAPixel(q->side * std::fabs(facing), distance, "square");
    } else if (const auto *p = std::get_if<PointPrimitive>(&scene[k])) {
      if (!inFront(p->position)) fail("the point is behind the camera");
    } else if (const auto *l = std::get_if<LinePrimitive>(&scene[k])) {
      if (l->geometry && distanceToLine(camera_in_object, l->point, l->direction) < 1e-6)
        fail("the camera lies on the line");
    }
  }
}

}  // namespace

vpHomogeneousMatrix TargetMotion::wMo(double t) const {
  return vpHomogeneousMatrix(
      vpTranslationVector(velocity[0] * t, velocity[1] * t, velocity[2] * t),
      vpThetaUVector(angular_velocity[0] * t, angular_velocity[1] * t, angular_velocity[2] * t));
}

vpHomogeneousMatrix poseFromVector(const std::vector<double> &p) {
  return vpHomogeneousMatrix(vpTranslationVector(p[0], p[1], p[2]),
                             vpThetaUVector(p[3] * kDegree, p[4] * kDegree, p[5] * kDegree));
}

Task parseTask(const std::string &yaml_text, const std::string &source, const std::string &base_dir) {
  const YAML::Node root = loadTaskYaml(yaml_text, source);
  Task task;
  task.source = source;
  if (!root.IsMap()) throw ConfigError(source, "", "expected a map of keys at the top level");
  Reader r(root, "", task.source);
  r.onlyKeys({"name", "camera", "scene", "pose", "control", "secondary", "tracker", "render", "target",
              "desired_features", "desired_depth"});
  task.name = r.text("name", std::filesystem::path(source).stem().string());
  if (!r.has("camera")) r.fail("camera", "missing key");
  task.camera = readCamera(r.child("camera"), base_dir);

  if (!r.has("scene")) r.fail("scene", "missing key");
  const YAML::Node scene = root["scene"];
  if (!scene.IsSequence() || scene.size() == 0) r.fail("scene", "expected a non-empty list of primitives");
  if (scene.size() > kMaxPrimitives)
    r.fail("scene", "at most " + std::to_string(kMaxPrimitives) + " primitives, got " + std::to_string(scene.size()));
  for (size_t k = 0; k < scene.size(); ++k) {
    task.scene.push_back(readPrimitive(Reader(scene[k], "scene[" + std::to_string(k) + "]", task.source)));
  }

  if (r.has("pose")) {
    const Reader pose = r.child("pose");
    pose.onlyKeys({"desired", "initial"});
    if (pose.has("desired")) task.cdMo = readPose(pose, "desired");
    if (pose.has("initial")) task.cMo = readPose(pose, "initial");
  }
  task.control = readControl(r.child("control"));
  task.secondary = readSecondary(r.child("secondary"), task.source, task.control.max_velocity);
  task.tracker = readTracker(r.child("tracker"));
  task.target = readTarget(r.child("target"));
  task.render = readRender(r.child("render"));
  readRenderOverrides(root, task, base_dir);
  if (r.has("desired_features")) task.desired_features = r.list("desired_features", 8 * kMaxPrimitives, kCoordinateRange);
  if (r.has("desired_depth")) task.desired_depth = r.number("desired_depth", Range{1e-4, 1e3});
  if (!task.cdMo && !task.desired_features)
    r.fail("pose.desired", "missing key (give pose.desired or desired_features)");

  for (const auto &[pose, key] : {std::pair{task.cdMo, "pose.desired"}, std::pair{task.cMo, "pose.initial"}}) {
    if (!pose) continue;
    // A line's half-plane (simulate's rendering) faces the desired camera unless the file says which way.
    const vpColVector c = pose->inverse().getTranslationVector();
    for (auto *scene : {&task.scene, &task.render.scene})
      for (auto &primitive : *scene)
        if (auto *l = std::get_if<LinePrimitive>(&primitive); l && l->geometry && !l->half_plane &&
                                                               distanceToLine(c, l->point, l->direction) > 1e-6)
          l->half_plane = defaultHalfPlane(*l, Vec3{c[0], c[1], c[2]});
    checkVisible(task, task.scene, *pose, key, "scene");
    if (!task.render.scene.empty()) checkVisible(task, task.render.scene, *pose, key, "render.scene");
  }
  return task;
}

Task loadTask(const std::string &path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw ConfigError(path, "", "cannot read the task file (no such file)");
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxTaskFileBytes)
    throw ConfigError(path, "", "the file is " + std::to_string(size) + " bytes, more than a task file's " +
                                    std::to_string(kMaxTaskFileBytes));
  std::ifstream file(path);
  if (!file) throw ConfigError(path, "", "cannot read the task file");
  std::stringstream text;
  text << file.rdbuf();
  return parseTask(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace primservo
