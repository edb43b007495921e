#pragma once
// A constant-velocity Kalman filter on one primitive's image parameters (a
// line's ρ, θ; an ellipse's centre and moments), on ViSP's
// vpLinearKalmanFilterInstantiation (state [value, rate] per parameter). It
// predicts where the primitive will be in the next frame and how sure it is,
// so that the trackers search there and a measurement far outside that
// uncertainty (another edge) can be refused: the innovation test.
//
// In the closed loop the camera's own motion is known: the image change it
// causes (L T_c dt, paper eq. 3) is added to the prediction as a control
// input, and the filter's rate then only learns what the camera does not
// explain (a moving target, model errors).

#include <vector>

#include <visp3/core/vpLinearKalmanFilterInstantiation.h>

namespace primservo {

struct MotionNoise {
  double measurement;  ///< standard deviation of one measurement, parameter units
  double acceleration; ///< standard deviation of the rate's change, parameter units / s^1.5
  double initial_rate; ///< standard deviation of the unknown rate at the start, parameter units / s
};

class MotionFilter {
 public:
  MotionFilter() = default;
  MotionFilter(std::vector<MotionNoise> noise, double dt);

  /// Forgets the motion: the next update() starts the filter at that value with an unknown rate.
  void reset() { started_ = false; }
  bool started() const { return started_; }

  /// The known change of the parameters before the next frame (closed loop: L T_c dt).
  void addKnownChange(const std::vector<double> &change);
  /// The parameters expected in the next frame, and their standard deviations
  /// (prediction and measurement noise: the innovation's).
  std::vector<double> predicted() const;
  std::vector<double> predictionSigma() const;

  /// Takes the measured parameters of this frame (after any alignment to predicted()).
  void update(const std::vector<double> &measured);
  /// A frame without a measurement (tracking lost): the prediction goes one frame further.
  void coast();

 private:
  std::vector<MotionNoise> noise_;
  double dt_ = 0.04;
  bool started_ = false;
  vpLinearKalmanFilterInstantiation kalman_;
};

}  // namespace primservo
