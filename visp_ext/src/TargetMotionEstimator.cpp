#include "visp_ext/TargetMotionEstimator.h"

#include <stdexcept>

namespace primservo {

TargetMotionEstimator::TargetMotionEstimator(AlphaBetaGamma gains) : gains_(gains) {
  if (!(gains.alpha > 0 && gains.alpha <= 1) || gains.beta < 0 || gains.gamma < 0)
    throw std::invalid_argument("alpha-beta-gamma gains need 0 < alpha <= 1, beta >= 0, gamma >= 0");
}

void TargetMotionEstimator::reset() {
  started_ = false;
  rate_.clear();
}

void TargetMotionEstimator::update(const vpColVector &e1, const vpColVector &camera_rate, double dt) {
  const unsigned n = e1.getRows();
  if (!started_ || previous_e1_.getRows() != n) {
    previous_e1_ = e1;
    z_ = vpColVector(n, 0.0);
    position_ = vpColVector(n, 0.0);
    rate_ = vpColVector(n, 0.0);
    acceleration_ = vpColVector(n, 0.0);
    started_ = true;
    return;
  }
  // What the camera's motion does not explain, accumulated.
  z_ += (e1 - previous_e1_) - camera_rate * dt;
  previous_e1_ = e1;
  // α-β-γ: predict, then correct with the residual.
  const vpColVector predicted = position_ + rate_ * dt + acceleration_ * (0.5 * dt * dt);
  const vpColVector residual = z_ - predicted;
  position_ = predicted + gains_.alpha * residual;
  rate_ = rate_ + acceleration_ * dt + (gains_.beta / dt) * residual;
  acceleration_ = acceleration_ + (2 * gains_.gamma / (dt * dt)) * residual;
}

}  // namespace primservo
