#pragma once
// A free-flying camera that integrates a velocity screw over the sampling
// time, as ViSP's vpSimulatorCamera does (saturation, by default at 1 m/s and
// 90°/s, all components scaled by the same factor; wMc ← wMc · exp(v dt)) — without
// linking visp_robot, whose dependencies (visp_gui, visp_io, Coin, Qt) cost
// every process start-up.

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace primservo {

class SimulatedCamera {
 public:
  explicit SimulatedCamera(double dt);
  void setPosition(const vpHomogeneousMatrix &wMc) { wMc_ = wMc; }
  const vpHomogeneousMatrix &position() const { return wMc_; }

  /// Limits (m/s, rad/s); vpSimulatorCamera's defaults: 1 m/s, 90°/s.
  void setMaxTranslationVelocity(double v) { max_translation_ = v; }
  void setMaxRotationVelocity(double w) { max_rotation_ = w; }
  /// v scaled down by the largest ratio of a component to its limit, if above 1.
  vpColVector saturate(const vpColVector &v) const;
  /// Applies the camera-frame velocity v (saturated) over dt.
  void setVelocity(const vpColVector &v);

 private:
  double dt_;
  double max_translation_, max_rotation_;
  vpHomogeneousMatrix wMc_;
};

}  // namespace primservo
