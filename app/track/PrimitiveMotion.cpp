#include "PrimitiveMotion.h"

#include <cmath>
#include <cstdio>

#include <visp3/core/vpMath.h>

#include "visp_ext/LineConvention.h"

namespace primservo {
namespace {

// Motion noise of a hand-held camera per frame (open loop), and what is left
// of it when the camera's own motion is fed in (closed loop).
constexpr double kMeasurementPx = 0.5, kMeasurementDeg = 0.2, kMeasurementMoment = 0.01;
constexpr double kAccelerationPx[2] = {12.0, 2.0};       // px / frame², open, closed loop
constexpr double kAccelerationDeg[2] = {3.0, 0.5};      // deg / frame²
constexpr double kAccelerationMoment[2] = {0.04, 0.01}; // relative / frame²
constexpr double kInitialRatePx[2] = {20.0, 2.0};       // px / frame
constexpr double kInitialRateDeg[2] = {3.0, 0.5};
constexpr double kInitialRateMoment[2] = {0.05, 0.01};
constexpr double kRangeSigmas = 2.5;   // the search covers this many standard deviations of the prediction
constexpr double kMomentGateFloor = 0.5;  // a moment may halve or double (relative to the larger of the two)
// An ellipse's centre may move up to its smaller semi-axis from the prediction
// whatever the filter's uncertainty: another ellipse alike, beside it, has its
// centre two semi-axes away at least (ViSP-images/ellipse-1 at `--step 3`: a
// 90 x 195 px ellipse 43 px from a prediction whose gate was 38 px was
// refused, though it was the ellipse, 0.8 px from the reference; half the
// semi-axis, 42 px, still refused it).
constexpr double kCentreGateSemiAxes = 1.0;

}  // namespace

std::vector<double> flattenMeasurement(const ImageMeasurement &m) {
  std::vector<double> v;
  for (const auto &l : m.lines) v.insert(v.end(), {l.rho, l.theta});
  if (m.ellipse) v.insert(v.end(), {m.ellipse->xc, m.ellipse->yc, m.ellipse->n20, m.ellipse->n11, m.ellipse->n02});
  for (const auto &p : m.points) v.insert(v.end(), {p.x, p.y});
  return v;
}

ImageMeasurement unflattenMeasurement(const ImageMeasurement &shape, const std::vector<double> &v) {
  ImageMeasurement m = shape;
  size_t i = 0;
  for (auto &l : m.lines) l.rho = v.at(i++), l.theta = v.at(i++);
  if (m.ellipse) *m.ellipse = {v.at(i), v.at(i + 1), v.at(i + 2), v.at(i + 3), v.at(i + 4)}, i += 5;
  for (auto &p : m.points) p.x = v.at(i++), p.y = v.at(i++);
  return m;
}

ImageMeasurement alignToReference(const ImageMeasurement &m, const ImageMeasurement &reference) {
  ImageMeasurement out = m;
  for (size_t k = 0; k < out.lines.size() && k < reference.lines.size(); ++k) {
    auto &l = out.lines[k];
    const auto &r = reference.lines[k];
    if (std::fabs(wrapAngle(l.theta - r.theta)) > M_PI / 2) l.rho = -l.rho, l.theta += M_PI;
    l.theta = r.theta + wrapAngle(l.theta - r.theta);
  }
  return out;
}

PrimitiveMotion::PrimitiveMotion(const TrackerSpec &settings, const vpCameraParameters &cam, double dt,
                                 bool camera_motion_known)
    : settings_(settings), cam_(cam), dt_(dt), known_(camera_motion_known) {}

std::vector<PrimitiveMotion::Kind> PrimitiveMotion::kinds(const ImageMeasurement &m) const {
  std::vector<Kind> k;
  for (size_t i = 0; i < m.lines.size(); ++i) k.insert(k.end(), {Kind::Position, Kind::Angle});
  if (m.ellipse) k.insert(k.end(), {Kind::Position, Kind::Position, Kind::Moment, Kind::Moment, Kind::Moment});
  for (size_t i = 0; i < m.points.size(); ++i) k.insert(k.end(), {Kind::Position, Kind::Position});
  return k;
}

void PrimitiveMotion::restart(const ImageMeasurement &m) {
  shape_ = m;
  const int mode = known_ ? 1 : 0;
  const double px = cam_.get_px();
  // Per frame → per second: a rate r per frame is r / dt; an acceleration a per
  // frame² is white noise of spectral density a² / dt³ (ViSP's constant-velocity Q).
  const double moment_scale = m.ellipse ? std::sqrt(std::fabs(m.ellipse->n20 * m.ellipse->n02)) : 0.0;
  std::vector<MotionNoise> noise;
  for (Kind kind : kinds(m)) {
    double unit = 1, measure = 0, accel = 0, rate = 0;
    switch (kind) {
      case Kind::Position: unit = 1 / px, measure = kMeasurementPx, accel = kAccelerationPx[mode], rate = kInitialRatePx[mode]; break;
      case Kind::Angle: unit = vpMath::rad(1), measure = kMeasurementDeg, accel = kAccelerationDeg[mode], rate = kInitialRateDeg[mode]; break;
      case Kind::Moment: unit = moment_scale, measure = kMeasurementMoment, accel = kAccelerationMoment[mode], rate = kInitialRateMoment[mode]; break;
    }
    noise.push_back({measure * unit, accel * unit / std::pow(dt_, 1.5), rate * unit / dt_});
  }
  filter_ = MotionFilter(noise, dt_);
  filter_.update(flattenMeasurement(m));
  frames_since_restart_ = 0;
}

double PrimitiveMotion::offPredictionPx(const ImageMeasurement &m) const {
  const auto p = predicted();
  if (!p) return 0;
  const auto z = flattenMeasurement(alignToReference(m, *p)), q = flattenMeasurement(*p);
  const auto k = kinds(shape_);
  double off = 0;
  for (size_t i = 0; i < z.size() && i < q.size() && i < k.size(); ++i)
    if (k[i] == Kind::Position) off = std::max(off, std::fabs(z[i] - q[i]) * cam_.get_px());
  return off;
}

double PrimitiveMotion::movedPx(const ImageMeasurement &m) const {
  const auto z = flattenMeasurement(alignToReference(m, shape_)), last = flattenMeasurement(shape_);
  const auto k = kinds(shape_);
  double moved = 0;
  for (size_t i = 0; i < z.size() && i < last.size() && i < k.size(); ++i)
    if (k[i] == Kind::Position) moved = std::max(moved, std::fabs(z[i] - last[i]) * cam_.get_px());
  return moved;
}

std::optional<ImageMeasurement> PrimitiveMotion::predicted() const {
  if (!filter_.started()) return std::nullopt;
  return unflattenMeasurement(shape_, filter_.predicted());
}

double PrimitiveMotion::positionSigmaPx() const {
  if (!filter_.started()) return 0;
  const auto sigma = filter_.predictionSigma();
  const auto k = kinds(shape_);
  double worst = 0;
  for (size_t i = 0; i < k.size(); ++i)
    if (k[i] == Kind::Position) worst = std::max(worst, sigma[i] * cam_.get_px());
  return worst;
}

TrackGuide PrimitiveMotion::guide() const {
  TrackGuide g;
  g.predicted = predicted();
  const double wanted = std::ceil(kRangeSigmas * positionSigmaPx());
  g.range = static_cast<unsigned>(std::clamp<double>(wanted, settings_.range, settings_.max_range));
  g.retry_range = static_cast<unsigned>(settings_.max_range);
  if (filter_.started()) g.accepts = [this](const ImageMeasurement &m) { return accepts(m); };
  return g;
}

bool PrimitiveMotion::accepts(const ImageMeasurement &m) const {
  try {
    gate(m, "");
    return true;
  } catch (const TrackingLost &) {
    return false;
  }
}

namespace {

/// How far moment i of an ellipse (xc yc n20 n11 n02) may be from a reference
/// value: kMomentGateFloor of the larger of the two; n11 (0 for a circle) at
/// the scale of n20 and n02 beside it.
double momentFloor(const std::vector<double> &reference, const std::vector<double> &z, size_t i) {
  return kMomentGateFloor * (i == 3 ? std::sqrt(std::max(std::fabs(reference[2] * reference[4]), std::fabs(z[2] * z[4])))
                                    : std::max(std::fabs(reference[i]), std::fabs(z[i])));
}

/// The smaller semi-axis of an ellipse (normalised units): 2 √λ_min of its moments' matrix.
double minorSemiAxis(const ImageEllipse &e) {
  const double mean = (e.n20 + e.n02) / 2, gap = std::hypot((e.n20 - e.n02) / 2, e.n11);
  return 2 * std::sqrt(std::max(0.0, mean - gap));
}

}  // namespace

void PrimitiveMotion::gate(const ImageMeasurement &m, const std::string &what) const {
  if (!filter_.started()) return;
  gateAround(filter_.predicted(), *predicted(), m, what, "its prediction");
}

bool PrimitiveMotion::acceptsAroundLast(const ImageMeasurement &m) const {
  if (!filter_.started()) return true;
  try {
    gateAround(flattenMeasurement(shape_), shape_, m, "", "where it was");
    return true;
  } catch (const TrackingLost &) {
    return false;
  }
}

void PrimitiveMotion::gateAround(const std::vector<double> &p, const ImageMeasurement &around,
                                 const ImageMeasurement &m, const std::string &what, const char *from) const {
  const auto z = flattenMeasurement(alignToReference(m, around));
  const auto sigma = filter_.predictionSigma();
  const auto k = kinds(shape_);
  if (z.size() != p.size()) return;
  static const char *names[] = {"rho", "theta", "xc", "yc", "n20", "n11", "n02"};
  const auto last = flattenMeasurement(shape_);  // the last accepted measurement
  const double centre_floor = m.ellipse && around.ellipse
                                  ? kCentreGateSemiAxes * std::min(minorSemiAxis(*m.ellipse), minorSemiAxis(*around.ellipse))
                                  : 0;
  for (size_t i = 0; i < z.size(); ++i) {
    double floor = 0, shown_scale = 1;
    const char *unit = "";
    switch (k[i]) {
      case Kind::Position:
        floor = std::max(settings_.max_jump_px / cam_.get_px(), centre_floor), shown_scale = cam_.get_px(), unit = " px";
        break;
      case Kind::Angle: floor = vpMath::rad(settings_.max_jump_deg), shown_scale = 180 / M_PI, unit = " deg"; break;
      case Kind::Moment:
        // A size may halve or double (a shape change the filter carried on,
        // after one blurred frame, must not make the true shape fail).
        floor = momentFloor(p, z, i);
        break;
    }
    const double limit = std::max(floor, settings_.gate_sigma * sigma[i]);
    const double innovation = std::fabs(z[i] - p[i]);
    // A size within a factor of two of the last frame's passes too: the filter
    // may have taken the fading of a motion blur (a small dot's moments fall
    // 30 % a frame as it stops) for a rate, and predict a size that never comes.
    if (k[i] == Kind::Moment && last.size() == z.size() && std::fabs(z[i] - last[i]) <= momentFloor(last, z, i)) continue;
    if (!(innovation <= limit)) {
      const char *name = m.lines.empty() ? names[2 + i] : names[i % 2];
      char text[200];
      std::snprintf(text, sizeof text, "%s: %s is %.3g%s from %s (gate %.3g%s): not the tracked object", what.c_str(),
                    name, innovation * shown_scale, unit, from, limit * shown_scale, unit);
      throw TrackingLost(text);
    }
  }
}

ImageMeasurement PrimitiveMotion::update(const ImageMeasurement &m) {
  if (!filter_.started() || flattenMeasurement(m).size() != flattenMeasurement(shape_).size()) {
    restart(m);
    return m;
  }
  const ImageMeasurement aligned = alignToReference(m, *predicted());
  filter_.update(flattenMeasurement(aligned));
  shape_ = aligned;
  ++frames_since_restart_;
  return aligned;
}

}  // namespace primservo
