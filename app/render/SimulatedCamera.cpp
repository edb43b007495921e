#include "SimulatedCamera.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

namespace primservo {

SimulatedCamera::SimulatedCamera(double dt) : dt_(dt), max_translation_(1.0), max_rotation_(vpMath::rad(90)) {}

vpColVector SimulatedCamera::saturate(const vpColVector &v) const {
  double scale = 1.0;
  for (unsigned i = 0; i < v.size(); ++i) {
    const double limit = i < 3 ? max_translation_ : max_rotation_;
    if (std::fabs(v[i]) > limit) scale = std::min(scale, limit / std::fabs(v[i]));
  }
  return v * scale;
}

void SimulatedCamera::setVelocity(const vpColVector &v) { wMc_ = wMc_ * vpExponentialMap::direct(saturate(v), dt_); }

}  // namespace primservo
