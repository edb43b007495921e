#pragma once
/*!
  \file TargetMotionEstimator.h
  Estimation of ∂e1/∂t, the part of the task's variation due to an autonomous
  target motion (paper §3, eq. 12–13: "it can be obtained using classical
  filtering techniques such as Kalman filter or α-β-γ filter").

  Between two iterations e1 changes by Δe1 = (∂e1/∂t) dt + W L⁺ L T_c dt: the
  camera's own motion explains the second term. Accumulating what it does not
  explain gives a "position" z of the target's effect on e1,
    z_k = z_{k−1} + (e1_k − e1_{k−1}) − W L⁺ L T_{c,k−1} dt,
  which an α-β-γ filter (one per component) turns into a rate ż = ∂ê1/∂t.
  With γ = 0 it is the α-β filter (constant target velocity).
*/

#include <visp3/core/vpColVector.h>

namespace primservo {

struct AlphaBetaGamma {
  double alpha = 0.5;   ///< position gain, (0, 1]
  double beta = 0.1;    ///< velocity gain
  double gamma = 0.0;   ///< acceleration gain (0: α-β filter)
};

class TargetMotionEstimator {
 public:
  explicit TargetMotionEstimator(AlphaBetaGamma gains = {});

  /// Feeds e1 at this iteration and the rate W L⁺ L T_c of e1 that the camera
  /// velocity applied since the previous iteration caused; dt since then.
  void update(const vpColVector &e1, const vpColVector &camera_rate, double dt);

  /// ∂ê1/∂t (zero until two iterations have been seen).
  const vpColVector &rate() const { return rate_; }
  void reset();

 private:
  AlphaBetaGamma gains_;
  bool started_ = false;
  vpColVector previous_e1_, z_, position_, rate_, acceleration_;
};

}  // namespace primservo
