#include <cmath>
#include "CommandSafety.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace primservo {

vpColVector SafeCommand::appliedVector() const {
  vpColVector v(6);
  for (unsigned i = 0; i < 6; ++i) v[i] = applied[i];
  return v;
}

SafeCommand limitCommand(const vpColVector &T_c, const VelocityLimits &limits) {
  SafeCommand command;
  for (unsigned i = 0; i < 6; ++i) {
    command.commanded[i] = i < T_c.getRows() ? T_c[i] : NAN;
    if (!std::isfinite(command.commanded[i])) command.finite = false;
  }
  if (!command.finite) return command;  // applied stays zero
  // One scale for the whole screw: the largest ratio |v_i| / limit_i brought to 1.
  double scale = 1.0;
  for (unsigned i = 0; i < 6; ++i) {
    const double limit = i < 3 ? limits.translation : limits.rotation;
    const double magnitude = std::fabs(command.commanded[i]);
    if (magnitude > limit) scale = std::min(scale, limit / magnitude);
  }
  command.saturated = scale < 1.0;
  for (unsigned i = 0; i < 6; ++i) {
    const double limit = i < 3 ? limits.translation : limits.rotation;
    // Clamped too, so that rounding in the scale can never leave an axis a hair over its limit.
    command.applied[i] = std::clamp(command.commanded[i] * scale, -limit, limit);
  }
  return command;
}

SafeCommand CommandGuard::check(int iteration, const vpColVector &T_c) {
  SafeCommand command = limitCommand(T_c, limits_);
  if (!command.finite) {
    char text[240];
    constexpr double deg = 180.0 / M_PI;  // what a person reads is in degrees
    std::snprintf(text, sizeof text,
                  "the control law gave a non-finite velocity T_c = [%g, %g, %g m/s, %g, %g, %g deg/s] at iteration %d: "
                  "zero velocity sent, loop stopped",
                  command.commanded[0], command.commanded[1], command.commanded[2], command.commanded[3] * deg,
                  command.commanded[4] * deg, command.commanded[5] * deg, iteration);
    stop_reason_ = text;
    return command;
  }
  if (command.saturated && saturated_count_++ == 0) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "primservo: warning: iteration %d: T_c exceeds control.max_velocity (%g m/s, %g deg/s) and is "
                  "scaled down to it; the log's 'saturated' column marks every such row\n",
                  iteration, limits_.translation, limits_.rotation * 180.0 / M_PI);
    std::cerr << text;
  }
  return command;
}

}  // namespace primservo
