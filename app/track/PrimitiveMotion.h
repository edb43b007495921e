#pragma once
// The motion model of one tracked primitive in the image: its measurement
// flattened into parameters (a line's ρ, θ; an ellipse's xc, yc, n20, n11,
// n02, normalised), a MotionFilter on them, the search range that follows the
// prediction's uncertainty, and the innovation gate that refuses a measurement
// too far from the prediction (another edge) while real, predicted motion
// passes, however fast.

#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>

#include "ImageMeasurement.h"
#include "MotionFilter.h"
#include "Task.h"
#include "Tracking.h"

namespace primservo {

std::vector<double> flattenMeasurement(const ImageMeasurement &m);
ImageMeasurement unflattenMeasurement(const ImageMeasurement &shape, const std::vector<double> &values);
/// Each line of m in the representation (ρ, θ) or (−ρ, θ ± π) nearest the
/// reference's line, θ continued across ±π: the filter sees a smooth signal.
ImageMeasurement alignToReference(const ImageMeasurement &m, const ImageMeasurement &reference);

class PrimitiveMotion {
 public:
  /// `camera_motion_known`: closed loop, where the camera's motion is fed in
  /// and only what it does not explain is left to the filter.
  PrimitiveMotion(const TrackerSpec &settings, const vpCameraParameters &cam, double dt, bool camera_motion_known);

  /// Starts from a measurement with an unknown motion (first initialisation).
  void restart(const ImageMeasurement &m);
  /// Where and how wide to search in the next frame, and the gate; the guide
  /// refers to this object, which must outlive its use.
  TrackGuide guide() const;
  /// The measurement expected in the next frame (nothing before the first one).
  std::optional<ImageMeasurement> predicted() const;
  /// Standard deviation of the prediction of the primitive's position, pixels.
  double positionSigmaPx() const;
  /// Throws TrackingLost when m is outside the gate around the prediction.
  void gate(const ImageMeasurement &m, const std::string &what) const;
  /// Whether m passes the gate.
  bool accepts(const ImageMeasurement &m) const;
  /// Whether m passes the same gate (as wide) around the last accepted
  /// measurement, where the primitive was: what a prediction that overshot
  /// (the camera stopped or turned back) leaves.
  bool acceptsAroundLast(const ImageMeasurement &m) const;
  /// Whether no frame has been measured since restart(): the rate is unknown.
  bool rateUnknown() const { return frames_since_restart_ == 0; }
  /// How far (pixels) m's position lies from the last accepted measurement's.
  double movedPx(const ImageMeasurement &m) const;
  /// How far (pixels) m's position lies from the prediction's (0 before the first frame).
  double offPredictionPx(const ImageMeasurement &m) const;
  /// How far (pixels) the prediction lies from the last accepted measurement: the motion expected.
  double predictedMotionPx() const { return predicted() ? movedPx(*predicted()) : 0; }
  /// Takes this frame's measurement (aligned to the prediction); returns it aligned.
  ImageMeasurement update(const ImageMeasurement &m);
  /// A frame without a measurement.
  void coast() { filter_.coast(); }
  /// The known change of the flattened parameters before the next frame.
  void addKnownChange(const std::vector<double> &change) { filter_.addKnownChange(change); }

 private:
  enum class Kind { Position, Angle, Moment };
  std::vector<Kind> kinds(const ImageMeasurement &m) const;
  /// The gate around `p` (the flattened `around`), throwing TrackingLost with
  /// "… from `from` …".
  void gateAround(const std::vector<double> &p, const ImageMeasurement &around, const ImageMeasurement &m,
                  const std::string &what, const char *from) const;

  TrackerSpec settings_;
  vpCameraParameters cam_;
  double dt_;
  bool known_;
  ImageMeasurement shape_;
  MotionFilter filter_;
  int frames_since_restart_ = 0;
};

}  // namespace primservo
