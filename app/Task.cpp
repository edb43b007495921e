#include "Task.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <visp3/core/vpXmlParserCamera.h>
#include <yaml-cpp/yaml.h>

namespace primservo {
namespace {

/// Reads typed values out of a YAML map, naming the key path in every error.
class Reader {
 public:
  Reader(const YAML::Node &node, std::string path, const std::string &source)
      : node_(node), path_(std::move(path)), source_(source) {}

  const std::string &path() const { return path_; }
  std::string keyPath(const std::string &key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] void fail(const std::string &key, const std::string &message) const {
    throw ConfigError(source_, keyPath(key), message);
  }

  bool has(const std::string &key) const {
    return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
  }

  /// Rejects keys outside `allowed`, to catch typos.
  void onlyKeys(const std::set<std::string> &allowed) const {
    if (!node_.IsMap()) throw ConfigError(source_, path_, "expected a map of keys");
    for (const auto &entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto &a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(key, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  template <class T> T get(const std::string &key) const {
    if (!has(key)) fail(key, "missing key");
    return as<T>(key);
  }
  template <class T> T get(const std::string &key, const T &fallback) const {
    return has(key) ? as<T>(key) : fallback;
  }
  double positive(const std::string &key, double fallback) const {
    const double value = get<double>(key, fallback);
    if (!(value > 0) || !std::isfinite(value)) fail(key, "must be positive (got " + std::to_string(value) + ")");
    return value;
  }
  double positive(const std::string &key) const {
    if (!has(key)) fail(key, "missing key");
    return positive(key, 0.0);
  }
  std::vector<double> vector(const std::string &key, size_t size) const {
    const auto v = get<std::vector<double>>(key);
    if (v.size() != size)
      fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
    for (double x : v)
      if (!std::isfinite(x)) fail(key, "expected finite numbers");
    return v;
  }
  /// A whole number in [1, max]: a fraction would be truncated, a huge size would not fit.
  int positiveInt(const std::string &key, int fallback, int max = 1 << 20) const {
    if (!has(key)) return fallback;
    const double value = get<double>(key);
    if (!(value >= 1 && value <= max && std::floor(value) == value))
      fail(key, "expected a whole number from 1 to " + std::to_string(max) + " (got " + node_[key].as<std::string>() + ")");
    return static_cast<int>(value);
  }
  Vec3 unitVector(const std::string &key) const {
    const auto v = vector(key, 3);
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n < 1e-12) fail(key, "must be a non-zero vector");
    return {v[0] / n, v[1] / n, v[2] / n};
  }
  Vec3 point(const std::string &key) const {
    const auto v = vector(key, 3);
    return {v[0], v[1], v[2]};
  }
  Reader child(const std::string &key) const { return Reader(node_[key], keyPath(key), source_); }
  const YAML::Node &node() const { return node_; }

 private:
  template <class T> T as(const std::string &key) const {
    try {
      return node_[key].as<T>();
    } catch (const YAML::Exception &) {
      fail(key, std::string("wrong type (expected ") + typeName<T>() + ")");
    }
  }
  template <class T> static const char *typeName() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    else if constexpr (std::is_same_v<T, int>) return "an integer";
    else if constexpr (std::is_same_v<T, bool>) return "true or false";
    else if constexpr (std::is_same_v<T, std::string>) return "a string";
    else return "a list of numbers";
  }

  YAML::Node node_;
  std::string path_;
  const std::string &source_;
};

constexpr double kDegree = M_PI / 180.0;

std::optional<ImageInit> readInit(const Reader &r, size_t min_points, const std::string &what) {
  if (!r.has("init")) return std::nullopt;
  const YAML::Node init = r.node()["init"];
  if (init.IsScalar()) {
    if (init.as<std::string>() != "auto") r.fail("init", "expected 'auto' or a list of [u, v] pixel points");
    return ImageInit{};
  }
  if (init.IsMap()) {
    // init: {auto: true, near: [[u, v], ...], roi: [u0, v0, u1, v1]}
    const Reader m = r.child("init");
    m.onlyKeys({"auto", "near", "roi"});
    if (!m.has("auto") || !m.node()["auto"].IsScalar() || m.node()["auto"].as<std::string>() != "true")
      m.fail("auto", "expected 'auto: true' (give points as a list instead of a map)");
    ImageInit result;
    if (m.has("near")) {
      try {
        for (const auto &p : m.node()["near"].as<std::vector<std::vector<double>>>()) {
          if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1])) m.fail("near", "each point must be [u, v] in pixels");
          result.near.push_back({p[0], p[1]});
        }
      } catch (const YAML::Exception &) {
        m.fail("near", "expected a list of [u, v] pixel points");
      }
      if (result.near.empty()) m.fail("near", "expected at least one [u, v] pixel point");
    }
    if (m.has("roi")) {
      std::vector<double> roi;
      try {
        roi = m.node()["roi"].as<std::vector<double>>();
      } catch (const YAML::Exception &) {
        m.fail("roi", "expected [u0, v0, u1, v1] in pixels");
      }
      if (roi.size() != 4 || !(roi[0] < roi[2]) || !(roi[1] < roi[3]))
        m.fail("roi", "expected [u0, v0, u1, v1] in pixels with u0 < u1 and v0 < v1");
      result.roi = std::array<double, 4>{roi[0], roi[1], roi[2], roi[3]};
    }
    return result;
  }
  ImageInit result;
  try {
    for (const auto &p : init.as<std::vector<std::vector<double>>>()) {
      if (p.size() != 2) r.fail("init", "each point must be [u, v] in pixels");
      result.points.push_back({p[0], p[1]});
    }
  } catch (const YAML::Exception &) {
    r.fail("init", "expected 'auto' or a list of [u, v] pixel points");
  }
  if (result.points.size() < min_points)
    r.fail("init", what + " needs at least " + std::to_string(min_points) + " points, got " +
                       std::to_string(result.points.size()));
  return result;
}

Primitive readPrimitive(const Reader &r) {
  if (!r.node().IsMap()) r.fail("", "expected a map with a 'type' key");
  const std::string type = r.get<std::string>("type");
  if (type == "cylinder") {
    r.onlyKeys({"type", "axis", "point", "radius", "length", "closed", "init"});
    CylinderPrimitive c;
    c.axis = r.unitVector("axis");
    c.point = r.point("point");
    c.radius = r.positive("radius");
    c.length = r.positive("length", 0.8);
    c.closed = r.get<bool>("closed", true);
    c.init = readInit(r, 4, "a cylinder (two points on each limb)");
    if (c.init && !c.init->automatic() && c.init->points.size() != 4)
      r.fail("init", "a cylinder takes four points: two on each limb");
    return c;
  }
  if (type == "sphere") {
    r.onlyKeys({"type", "center", "radius", "init"});
    SpherePrimitive s;
    s.center = r.point("center");
    s.radius = r.positive("radius");
    s.init = readInit(r, 5, "an ellipse");
    return s;
  }
  if (type == "square") {
    r.onlyKeys({"type", "center", "normal", "side", "init"});
    SquarePrimitive s;
    s.center = r.point("center");
    s.normal = r.unitVector("normal");
    s.side = r.positive("side");
    s.init = readInit(r, 4, "a square (its four corners)");
    if (s.init && !s.init->automatic() && s.init->points.size() != 4)
      r.fail("init", "a square takes its four corners, in order around it");
    return s;
  }
  if (type == "line") {
    r.onlyKeys({"type", "point", "direction", "init"});
    LinePrimitive l;
    l.geometry = r.has("point") || r.has("direction");
    if (l.geometry) {
      l.point = r.point("point");
      l.direction = r.unitVector("direction");
    }
    l.init = readInit(r, 2, "a line");
    if (l.init && !l.init->automatic() && l.init->points.size() != 2)
      r.fail("init", "a line takes two points [[u1, v1], [u2, v2]]");
    return l;
  }
  if (type == "point") {
    r.onlyKeys({"type", "position"});
    return PointPrimitive{r.point("position")};
  }
  if (type == "ellipse") {
    r.onlyKeys({"type", "init"});
    return EllipsePrimitive{readInit(r, 5, "an ellipse")};
  }
  r.fail("type", "unknown primitive '" + type + "' (expected cylinder, sphere, square, line, point or ellipse)");
}

CameraSpec readCamera(const Reader &r, const std::string &base_dir) {
  if (!r.node().IsMap()) r.fail("", "expected a map of camera keys (px, py, u0, v0 or xml, name)");
  CameraSpec spec;
  if (r.has("xml")) {
    r.onlyKeys({"xml", "name", "width", "height"});
    std::filesystem::path file = r.get<std::string>("xml");
    if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
    if (!std::filesystem::exists(file)) r.fail("xml", "no such file: " + file.string());
    spec.width = static_cast<unsigned>(r.positiveInt("width", 640, 1 << 15));
    spec.height = static_cast<unsigned>(r.positiveInt("height", 480, 1 << 15));
    const std::string name = r.get<std::string>("name", std::string("Camera"));
    vpXmlParserCamera parser;
    // Distortion is used when the file has it; ViSP picks the model we ask for.
    for (auto model : {vpCameraParameters::perspectiveProjWithDistortion,
                       vpCameraParameters::perspectiveProjWithoutDistortion}) {
      if (parser.parse(spec.cam, file.string(), name, model, spec.width, spec.height) ==
          vpXmlParserCamera::SEQUENCE_OK) {
        spec.distorted = model == vpCameraParameters::perspectiveProjWithDistortion &&
                         (spec.cam.get_kud() != 0 || spec.cam.get_kdu() != 0);
        return spec;
      }
    }
    r.fail("name", "camera '" + name + "' of size " + std::to_string(spec.width) + "x" +
                       std::to_string(spec.height) + " not found in " + file.string());
  }
  r.onlyKeys({"px", "py", "u0", "v0", "kud", "kdu", "width", "height"});
  const double px = r.positive("px"), py = r.positive("py");
  const double u0 = r.get<double>("u0"), v0 = r.get<double>("v0");
  spec.width = static_cast<unsigned>(r.positiveInt("width", 640, 1 << 15));
  spec.height = static_cast<unsigned>(r.positiveInt("height", 480, 1 << 15));
  if (r.has("kud") || r.has("kdu")) {
    spec.cam.initPersProjWithDistortion(px, py, u0, v0, r.get<double>("kud", 0.0), r.get<double>("kdu", 0.0));
    spec.distorted = true;
  } else {
    spec.cam.initPersProjWithoutDistortion(px, py, u0, v0);
  }
  return spec;
}

vpHomogeneousMatrix readPose(const Reader &r, const std::string &key) {
  return poseFromVector(r.vector(key, 6));
}

ControlSpec readControl(const Reader &r) {
  ControlSpec c;
  if (!r.node().IsDefined()) return c;
  r.onlyKeys({"lambda", "interaction", "dt", "iterations", "convergence_threshold", "W", "target_motion"});
  c.lambda = r.positive("lambda", c.lambda);
  const std::string interaction = r.get<std::string>("interaction", "desired");
  if (interaction == "desired") c.interaction = InteractionMode::Desired;
  else if (interaction == "current") c.interaction = InteractionMode::Current;
  else if (interaction == "mean") c.interaction = InteractionMode::Mean;
  else r.fail("interaction", "expected desired, current or mean (got '" + interaction + "')");
  c.dt = r.positive("dt", c.dt);
  c.iterations = r.positiveInt("iterations", c.iterations, 100000000);
  c.convergence_threshold = r.positive("convergence_threshold", c.convergence_threshold);
  if (r.has("W")) {
    const auto rows = r.get<std::vector<std::vector<double>>>("W");
    if (rows.empty()) r.fail("W", "expected a list of rows of 6 numbers");
    vpMatrix W(static_cast<unsigned>(rows.size()), 6);
    for (size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != 6) r.fail("W", "row " + std::to_string(i) + " must have 6 numbers");
      for (unsigned j = 0; j < 6; ++j) W[i][j] = rows[i][j];
    }
    c.W = W;
  }
  if (r.has("target_motion")) {
    const Reader f = r.child("target_motion");
    f.onlyKeys({"alpha", "beta", "gamma"});
    AlphaBetaGamma gains;
    gains.alpha = f.positive("alpha", gains.alpha);
    if (gains.alpha > 1) f.fail("alpha", "must be in (0, 1]");
    gains.beta = f.get<double>("beta", gains.beta);
    if (gains.beta < 0) f.fail("beta", "must be >= 0");
    gains.gamma = f.get<double>("gamma", gains.gamma);
    if (gains.gamma < 0) f.fail("gamma", "must be >= 0");
    c.target_motion = gains;
  }
  return c;
}

std::optional<TargetMotion> readTarget(const Reader &r) {
  if (!r.node().IsDefined()) return std::nullopt;
  r.onlyKeys({"velocity", "angular_velocity", "from"});
  TargetMotion m;
  if (r.has("velocity")) m.velocity = r.point("velocity");
  if (r.has("angular_velocity")) {
    const Vec3 w = r.point("angular_velocity");
    for (int i = 0; i < 3; ++i) m.angular_velocity[i] = w[i] * kDegree;
  }
  m.from = r.get<int>("from", 0);
  if (m.from < 0) r.fail("from", "must be >= 0");
  return m;
}

std::vector<TrajectorySegment> readSecondary(const Reader &r, const std::string &source) {
  std::vector<TrajectorySegment> segments;
  if (!r.node().IsDefined() || r.node().IsNull()) return segments;
  if (!r.node().IsSequence()) r.fail("", "expected a list of {axis, velocity, from, to}");
  for (size_t k = 0; k < r.node().size(); ++k) {
    Reader s(r.node()[k], "secondary[" + std::to_string(k) + "]", source);
    s.onlyKeys({"axis", "velocity", "from", "to"});
    TrajectorySegment segment;
    const std::string axis = s.get<std::string>("axis");
    segment.axis = cameraAxisIndex(axis);
    if (segment.axis < 0) s.fail("axis", "expected vx, vy, vz, wx, wy or wz (got '" + axis + "')");
    segment.velocity = s.get<double>("velocity");
    segment.from = s.get<int>("from");
    segment.to = s.get<int>("to");
    if (segment.from < 0 || segment.to <= segment.from) s.fail("to", "expected 0 <= from < to");
    segments.push_back(segment);
  }
  return segments;
}

TrackerSpec readTracker(const Reader &r) {
  TrackerSpec t;
  if (!r.node().IsDefined()) return t;
  r.onlyKeys({"range", "max_range", "threshold", "sample_step", "mask_size", "ellipse_sample_step", "max_jump_px",
              "max_jump_deg", "gate_sigma", "min_site_fraction", "max_residual_px", "redetect_frames", "redetect_gate_px"});
  t.range = r.positiveInt("range", t.range, 100);
  t.max_range = r.positiveInt("max_range", std::max(t.max_range, t.range), 200);
  if (t.max_range < t.range) r.fail("max_range", "must be at least tracker.range (" + std::to_string(t.range) + ")");
  t.gate_sigma = r.positive("gate_sigma", t.gate_sigma);
  t.min_site_fraction = r.positive("min_site_fraction", t.min_site_fraction);
  if (t.min_site_fraction > 1) r.fail("min_site_fraction", "must be in (0, 1]");
  t.max_residual_px = r.positive("max_residual_px", t.max_residual_px);
  t.redetect_frames = r.positiveInt("redetect_frames", t.redetect_frames, 10000);
  t.redetect_gate_px = r.positive("redetect_gate_px", t.redetect_gate_px);
  t.threshold = r.positive("threshold", t.threshold);
  t.sample_step = r.positiveInt("sample_step", t.sample_step, 1000);
  t.mask_size = r.positiveInt("mask_size", t.mask_size, 31);
  t.ellipse_sample_step = r.positiveInt("ellipse_sample_step", t.ellipse_sample_step, 90);
  t.max_jump_px = r.positive("max_jump_px", t.max_jump_px);
  t.max_jump_deg = r.positive("max_jump_deg", t.max_jump_deg);
  return t;
}

RenderSpec readRender(const Reader &r) {
  RenderSpec spec;
  if (!r.node().IsDefined()) return spec;
  r.onlyKeys({"noise_sigma", "blur_sigma", "seed", "background", "textured_background", "light_gradient", "camera",
              "scene"});
  auto &s = spec.settings;
  s.noise_sigma = r.get<double>("noise_sigma", s.noise_sigma);
  if (s.noise_sigma < 0) r.fail("noise_sigma", "must be >= 0");
  s.blur_sigma = r.get<double>("blur_sigma", s.blur_sigma);
  if (s.blur_sigma < 0) r.fail("blur_sigma", "must be >= 0");
  s.seed = static_cast<unsigned>(r.get<int>("seed", static_cast<int>(s.seed)));
  s.background = r.get<double>("background", s.background);
  s.textured_background = r.get<bool>("textured_background", s.textured_background);
  s.light_gradient = r.get<double>("light_gradient", s.light_gradient);
  return spec;
}

/// `base` with the keys of `overrides` replaced or added (render.camera, render.scene[k]).
YAML::Node merged(const YAML::Node &base, const YAML::Node &overrides) {
  YAML::Node result = YAML::Clone(base);
  for (const auto &entry : overrides) result[entry.first.as<std::string>()] = YAML::Clone(entry.second);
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

/// The camera must see every primitive from outside it and in front of it, and
/// must not lie on a line (its image would be a point). `scene_key` names the
/// list checked ("scene" or "render.scene"), `pose_key` the pose.
void checkVisible(const Task &task, const std::vector<Primitive> &scene, const vpHomogeneousMatrix &cMo,
                  const std::string &pose_key, const std::string &scene_key) {
  const vpColVector camera_in_object = cMo.inverse().getTranslationVector();
  for (size_t k = 0; k < scene.size(); ++k) {
    const std::string where = scene_key + "[" + std::to_string(k) + "]";
    auto fail = [&](const std::string &what) { throw ConfigError(task.source, pose_key, what + " (" + where + ")"); };
    auto inFront = [&](const Vec3 &p) { return inCamera(cMo, p)[2] > 1e-6; };
    if (const auto *c = std::get_if<CylinderPrimitive>(&scene[k])) {
      if (distanceToLine(camera_in_object, c->point, c->axis) <= c->radius * 1.0001)
        fail("the camera is inside the cylinder");
      if (!inFront(c->point)) fail("the camera looks away from the cylinder");
    } else if (const auto *s = std::get_if<SpherePrimitive>(&scene[k])) {
      vpColVector d(3);
      for (int i = 0; i < 3; ++i) d[i] = camera_in_object[i] - s->center[i];
      if (d.frobeniusNorm() <= s->radius * 1.0001) fail("the camera is inside the sphere");
      if (!inFront(s->center)) fail("the camera looks away from the sphere");
    } else if (const auto *q = std::get_if<SquarePrimitive>(&scene[k])) {
      for (const auto &corner : squareCorners(*q))
        if (!inFront(corner)) fail("a corner is behind the camera: the camera does not see all of the square");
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
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception &error) {
    throw ConfigError(source, "", std::string("not valid YAML: ") + error.what());
  }
  Task task;
  task.source = source;
  if (!root.IsMap()) throw ConfigError(source, "", "expected a map of keys at the top level");
  Reader r(root, "", task.source);
  r.onlyKeys({"name", "camera", "scene", "pose", "control", "secondary", "tracker", "render", "target",
              "desired_features", "desired_depth"});
  task.name = r.get<std::string>("name", std::filesystem::path(source).stem().string());
  if (!r.has("camera")) r.fail("camera", "missing key");
  task.camera = readCamera(r.child("camera"), base_dir);

  if (!r.has("scene")) r.fail("scene", "missing key");
  const YAML::Node scene = root["scene"];
  if (!scene.IsSequence() || scene.size() == 0) r.fail("scene", "expected a non-empty list of primitives");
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
  task.secondary = readSecondary(r.child("secondary"), task.source);
  task.tracker = readTracker(r.child("tracker"));
  task.target = readTarget(r.child("target"));
  task.render = readRender(r.child("render"));
  readRenderOverrides(root, task, base_dir);
  if (r.has("desired_features")) task.desired_features = r.get<std::vector<double>>("desired_features");
  if (r.has("desired_depth")) task.desired_depth = r.positive("desired_depth");
  if (!task.cdMo && !task.desired_features)
    r.fail("pose.desired", "missing key (give pose.desired or desired_features)");

  for (const auto &[pose, key] : {std::pair{task.cdMo, "pose.desired"}, std::pair{task.cMo, "pose.initial"}}) {
    if (!pose) continue;
    checkVisible(task, task.scene, *pose, key, "scene");
    if (!task.render.scene.empty()) checkVisible(task, task.render.scene, *pose, key, "render.scene");
  }
  return task;
}

Task loadTask(const std::string &path) {
  std::ifstream file(path);
  if (!file) throw ConfigError(path, "", "cannot read the task file");
  std::stringstream text;
  text << file.rdbuf();
  return parseTask(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace primservo
