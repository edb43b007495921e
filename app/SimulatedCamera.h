#pragma once
// A free-flying camera that integrates a velocity screw over the sampling
// time, as ViSP's vpSimulatorCamera does (saturation at 1 m/s and 90°/s, all
// components scaled by the same factor; wMc ← wMc · exp(v dt)) — without
// linking visp_robot, whose dependencies (visp_gui, visp_io, Coin, Qt) cost
// every process start-up.

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace primservo {

class SimulatedCamera {
 public:
  static constexpr double kMaxTranslation = 1.0;  ///< m/s, vpSimulatorCamera's default
  static double maxRotation();                    ///< rad/s: 90°/s, vpSimulatorCamera's default

  explicit SimulatedCamera(double dt) : dt_(dt) {}
  void setPosition(const vpHomogeneousMatrix &wMc) { wMc_ = wMc; }
  const vpHomogeneousMatrix &position() const { return wMc_; }

  /// v scaled down by the largest ratio of a component to its limit, if above 1.
  static vpColVector saturate(const vpColVector &v);
  /// Applies the camera-frame velocity v (saturated) over dt.
  void setVelocity(const vpColVector &v);

 private:
  double dt_;
  vpHomogeneousMatrix wMc_;
};

}  // namespace primservo
