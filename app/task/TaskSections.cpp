#include "TaskSections.h"

#include <algorithm>
#include <cmath>

namespace primservo {
namespace {

/// Sizes of solids, metres: from a micrometre to a kilometre.
const Range kSizeRange{1e-6, 1e3};
/// Pixel coordinates of init points.
const Range kPixelRange = Range::symmetric(1e5);
constexpr size_t kMaxInitPoints = 1000;

std::optional<ImageInit> readInit(const Reader &r, size_t min_points, const std::string &what) {
  if (!r.has("init")) return std::nullopt;
  const YAML::Node init = r.node()["init"];
  if (init.IsScalar()) {
    if (init.Scalar() != "auto") r.fail("init", "expected 'auto' or a list of [u, v] pixel points");
    return ImageInit{};
  }
  if (init.IsMap()) {
    // init: {auto: true, near: [[u, v], ...], roi: [u0, v0, u1, v1]}
    const Reader m = r.child("init");
    m.onlyKeys({"auto", "near", "roi"});
    if (!m.has("auto") || !m.node()["auto"].IsScalar() || m.node()["auto"].Scalar() != "true")
      m.fail("auto", "expected 'auto: true' (give points as a list instead of a map)");
    ImageInit result;
    if (m.has("near"))
      for (const auto &p : m.rows("near", 2, kMaxInitPoints, kPixelRange)) result.near.push_back({p[0], p[1]});
    if (m.has("roi")) {
      const auto roi = m.vector("roi", 4, kPixelRange);
      if (!(roi[0] < roi[2]) || !(roi[1] < roi[3]))
        m.fail("roi", "expected [u0, v0, u1, v1] in pixels with u0 < u1 and v0 < v1");
      result.roi = std::array<double, 4>{roi[0], roi[1], roi[2], roi[3]};
    }
    return result;
  }
  if (!init.IsSequence()) r.fail("init", "expected 'auto' or a list of [u, v] pixel points");
  ImageInit result;
  for (const auto &p : r.rows("init", 2, kMaxInitPoints, kPixelRange)) result.points.push_back({p[0], p[1]});
  if (result.points.size() < min_points)
    r.fail("init", what + " needs at least " + std::to_string(min_points) + " points, got " +
                       std::to_string(result.points.size()));
  return result;
}

}  // namespace

Primitive readPrimitive(const Reader &r) {
  if (!r.node().IsMap()) r.fail("", "expected a map with a 'type' key");
  const std::string type = r.text("type");
  if (type == "cylinder") {
    r.onlyKeys({"type", "axis", "point", "radius", "length", "closed", "init"});
    CylinderPrimitive c;
    c.axis = r.unitVector("axis");
    c.point = r.point("point");
    c.radius = r.number("radius", kSizeRange);
    c.length = r.number("length", 0.8, kSizeRange);
    c.closed = r.flag("closed", true);
    c.init = readInit(r, 4, "a cylinder (two points on each limb)");
    if (c.init && !c.init->automatic() && c.init->points.size() != 4)
      r.fail("init", "a cylinder takes four points: two on each limb");
    return c;
  }
  if (type == "sphere") {
    r.onlyKeys({"type", "center", "radius", "init"});
    SpherePrimitive s;
    s.center = r.point("center");
    s.radius = r.number("radius", kSizeRange);
    s.init = readInit(r, 5, "an ellipse");
    return s;
  }
  if (type == "square") {
    r.onlyKeys({"type", "center", "normal", "side", "init"});
    SquarePrimitive s;
    s.center = r.point("center");
    s.normal = r.unitVector("normal");
    s.side = r.number("side", kSizeRange);
    s.init = readInit(r, 4, "a square (its four corners)");
    if (s.init && !s.init->automatic() && s.init->points.size() != 4)
      r.fail("init", "a square takes its four corners, in order around it");
    return s;
  }
  if (type == "line") {
    r.onlyKeys({"type", "point", "direction", "half_plane", "init"});
    LinePrimitive l;
    l.geometry = r.has("point") || r.has("direction");
    if (l.geometry) {
      l.point = r.point("point");
      l.direction = r.unitVector("direction");
    }
    if (r.has("half_plane")) {
      if (!l.geometry) r.fail("half_plane", "a line known only in the image is not rendered (give point and direction)");
      Vec3 side = r.unitVector("half_plane");
      const double along = side[0] * l.direction[0] + side[1] * l.direction[1] + side[2] * l.direction[2];
      if (std::fabs(along) > 0.9998) r.fail("half_plane", "parallel to the line's direction (within 1 degree)");
      for (int i = 0; i < 3; ++i) side[i] -= along * l.direction[i];
      const double n = std::sqrt(side[0] * side[0] + side[1] * side[1] + side[2] * side[2]);
      for (int i = 0; i < 3; ++i) side[i] /= n;
      l.half_plane = side;
    }
    l.init = readInit(r, 2, "a line");
    if (l.init && !l.init->automatic() && l.init->points.size() != 2)
      r.fail("init", "a line takes two points [[u1, v1], [u2, v2]]");
    return l;
  }
  if (type == "point") {
    r.onlyKeys({"type", "position", "radius", "init"});
    PointPrimitive p;
    p.position = r.point("position");
    p.radius = r.number("radius", p.radius, kSizeRange);
    p.init = readInit(r, 1, "a point (the dot's centre)");
    if (p.init && !p.init->automatic() && p.init->points.size() != 1)
      r.fail("init", "a point takes one point [[u, v]]: the dot's centre");
    return p;
  }
  if (type == "ellipse") {
    r.onlyKeys({"type", "init"});
    return EllipsePrimitive{readInit(r, 5, "an ellipse")};
  }
  r.fail("type", "unknown primitive '" + type + "' (expected cylinder, sphere, square, line, point or ellipse)");
}

vpHomogeneousMatrix readPose(const Reader &r, const std::string &key) {
  const auto p = r.vector(key, 6, kCoordinateRange);
  for (int i = 3; i < 6; ++i)
    if (std::fabs(p[i]) > 360) r.fail(key, "the rotation θu is in degrees, each component in [-360, 360]");
  return poseFromVector(p);
}

ControlSpec readControl(const Reader &r) {
  ControlSpec c;
  if (!r.node().IsDefined()) return c;
  r.onlyKeys({"lambda", "interaction", "dt", "iterations", "convergence_threshold", "W", "target_motion",
              "max_velocity"});
  if (r.has("lambda") && r.node()["lambda"].IsMap()) {
    // λ(‖e‖∞) of ViSP's vpAdaptiveGain: λ(0) = zero, λ(∞) = infinity, λ'(0) = slope.
    const Reader g = r.child("lambda");
    g.onlyKeys({"zero", "infinity", "slope"});
    const double zero = g.number("zero", Range::positive(100)), infinity = g.number("infinity", Range::positive(100));
    const double slope = g.number("slope", Range::positive(1e6));
    if (!(infinity < zero)) g.fail("infinity", "must be below lambda.zero (the gain far from convergence is the lower one)");
    c.adaptive_lambda = std::array<double, 3>{zero, infinity, slope};
    c.lambda = zero;
  } else {
    c.lambda = r.number("lambda", c.lambda, Range::positive(100));
  }
  const std::string interaction = r.text("interaction", "desired");
  if (interaction == "desired") c.interaction = InteractionMode::Desired;
  else if (interaction == "current") c.interaction = InteractionMode::Current;
  else if (interaction == "mean") c.interaction = InteractionMode::Mean;
  else r.fail("interaction", "expected desired, current or mean (got '" + interaction + "')");
  c.dt = r.number("dt", c.dt, Range{1e-4, 10});
  c.iterations = static_cast<int>(r.whole("iterations", c.iterations, 1, 1000000));
  c.convergence_threshold = r.number("convergence_threshold", c.convergence_threshold, Range::positive(1e3));
  if (r.has("W")) {
    const auto rows = r.rows("W", 6, 64, Range::symmetric(1e6));
    vpMatrix W(static_cast<unsigned>(rows.size()), 6);
    for (size_t i = 0; i < rows.size(); ++i)
      for (unsigned j = 0; j < 6; ++j) W[i][j] = rows[i][j];
    c.W = W;
  }
  if (r.has("target_motion")) {
    const Reader f = r.child("target_motion");
    f.onlyKeys({"alpha", "beta", "gamma"});
    AlphaBetaGamma gains;
    gains.alpha = f.number("alpha", gains.alpha, Range::positive(1));
    gains.beta = f.number("beta", gains.beta, Range{0, 2});
    gains.gamma = f.number("gamma", gains.gamma, Range{0, 2});
    c.target_motion = gains;
  }
  if (r.has("max_velocity")) {
    const auto limits = r.vector("max_velocity", 2, Range::symmetric(1e6));
    if (!Range::positive(10).contains(limits[0]))
      r.fail("max_velocity", "the translation limit (m/s) must be in " + Range::positive(10).text());
    if (!Range::positive(360).contains(limits[1]))
      r.fail("max_velocity", "the rotation limit (deg/s) must be in " + Range::positive(360).text());
    c.max_velocity = {limits[0], limits[1] * kDegree};
  }
  return c;
}

std::optional<TargetMotion> readTarget(const Reader &r) {
  if (!r.node().IsDefined()) return std::nullopt;
  r.onlyKeys({"velocity", "angular_velocity", "from"});
  TargetMotion m;
  if (r.has("velocity")) {
    const auto v = r.vector("velocity", 3, Range::symmetric(10));
    m.velocity = {v[0], v[1], v[2]};
  }
  if (r.has("angular_velocity")) {
    const auto w = r.vector("angular_velocity", 3, Range::symmetric(360));
    for (int i = 0; i < 3; ++i) m.angular_velocity[i] = w[i] * kDegree;
  }
  m.from = static_cast<int>(r.whole("from", 0, 0, 1000000));
  return m;
}

std::vector<TrajectorySegment> readSecondary(const Reader &r, const std::string &source, const VelocityLimits &limits) {
  std::vector<TrajectorySegment> segments;
  if (!r.node().IsDefined() || r.node().IsNull()) return segments;
  if (!r.node().IsSequence()) r.fail("", "expected a list of {axis, velocity, from, to}");
  for (size_t k = 0; k < r.node().size(); ++k) {
    Reader s(r.node()[k], "secondary[" + std::to_string(k) + "]", source);
    s.onlyKeys({"axis", "velocity", "from", "to"});
    TrajectorySegment segment;
    const std::string axis = s.text("axis");
    segment.axis = cameraAxisIndex(axis);
    if (segment.axis < 0) s.fail("axis", "expected vx, vy, vz, wx, wy or wz (got '" + axis + "')");
    // Within the velocity limits: m/s on translation axes, deg/s on rotation axes (converted here).
    const bool rotation = segment.axis >= 3;
    const double bound = rotation ? limits.rotation / kDegree : limits.translation;
    segment.velocity = s.number("velocity", Range::symmetric(bound)) * (rotation ? kDegree : 1.0);
    segment.from = static_cast<int>(s.whole("from", 0, 100000000));
    segment.to = static_cast<int>(s.whole("to", 0, 100000000));
    if (segment.to <= segment.from) s.fail("to", "expected 0 <= from < to");
    segments.push_back(segment);
  }
  return segments;
}

TrackerSpec readTracker(const Reader &r) {
  TrackerSpec t;
  if (!r.node().IsDefined()) return t;
  r.onlyKeys({"range", "max_range", "threshold", "sample_step", "mask_size", "ellipse_sample_step", "max_jump_px",
              "max_jump_deg", "gate_sigma", "min_site_fraction", "max_residual_px", "redetect_frames", "redetect_gate_px"});
  t.range = static_cast<int>(r.whole("range", t.range, 1, 100));
  t.max_range = static_cast<int>(r.whole("max_range", std::max(t.max_range, t.range), 1, 200));
  if (t.max_range < t.range) r.fail("max_range", "must be at least tracker.range (" + std::to_string(t.range) + ")");
  t.gate_sigma = r.number("gate_sigma", t.gate_sigma, Range::positive(1e3));
  t.min_site_fraction = r.number("min_site_fraction", t.min_site_fraction, Range::positive(1));
  t.max_residual_px = r.number("max_residual_px", t.max_residual_px, Range::positive(1e3));
  t.redetect_frames = static_cast<int>(r.whole("redetect_frames", t.redetect_frames, 1, 10000));
  t.redetect_gate_px = r.number("redetect_gate_px", t.redetect_gate_px, Range::positive(1e5));
  t.threshold = r.number("threshold", t.threshold, Range::positive(1e8));
  t.sample_step = static_cast<int>(r.whole("sample_step", t.sample_step, 1, 1000));
  t.mask_size = static_cast<int>(r.whole("mask_size", t.mask_size, 1, 31));
  t.ellipse_sample_step = static_cast<int>(r.whole("ellipse_sample_step", t.ellipse_sample_step, 1, 90));
  t.max_jump_px = r.number("max_jump_px", t.max_jump_px, Range::positive(1e4));
  t.max_jump_deg = r.number("max_jump_deg", t.max_jump_deg, Range::positive(180));
  return t;
}

RenderSpec readRender(const Reader &r) {
  RenderSpec spec;
  if (!r.node().IsDefined()) return spec;
  r.onlyKeys({"noise_sigma", "blur_sigma", "seed", "background", "textured_background", "light_gradient", "camera",
              "scene", "feature_noise"});
  auto &s = spec.settings;
  s.noise_sigma = r.number("noise_sigma", s.noise_sigma, Range{0, 64});
  s.blur_sigma = r.number("blur_sigma", s.blur_sigma, Range{0, 10});
  s.seed = static_cast<unsigned>(r.whole("seed", s.seed, 0, 4294967295L));
  s.background = r.number("background", s.background, Range{0, 255});
  s.textured_background = r.flag("textured_background", s.textured_background);
  s.light_gradient = r.number("light_gradient", s.light_gradient, Range::symmetric(255));
  s.feature_noise = r.number("feature_noise", s.feature_noise, Range{0, 1});  // simulate --geometric, feature units
  return spec;
}

}  // namespace primservo
