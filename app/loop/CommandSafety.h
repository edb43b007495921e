#pragma once
// The last step between the control law and the camera: whatever T_c the
// task function produced (eq. 12), what is sent is finite and within
// control.max_velocity. A velocity beyond the limits is scaled down as a
// whole (its direction kept, like ViSP's vpRobot::saturateVelocities); a
// non-finite T_c is never sent: the command is zero and the loop stops.

#include <array>
#include <cmath>
#include <string>

#include <visp3/core/vpColVector.h>

namespace primservo {

/// control.max_velocity: largest |v| per translation axis (m/s) and |ω| per
/// rotation axis (rad/s here; deg/s in the task file). The defaults are
/// vpSimulatorCamera's own limits.
struct VelocityLimits {
  double translation = 1.0;         ///< m/s
  double rotation = M_PI / 2.0;     ///< rad/s (90 deg/s)
};

/// One command, as computed and as sent.
struct SafeCommand {
  std::array<double, 6> commanded{};  ///< T_c from the control law (may be non-finite)
  std::array<double, 6> applied{};    ///< what is sent: finite, within the limits
  bool saturated = false;             ///< applied = commanded scaled down
  bool finite = true;                 ///< false: T_c had a NaN or an infinity, applied is zero
  bool stop = false;                  ///< a stop was requested before this row: applied is zero
  vpColVector appliedVector() const;
};

/// Makes `T_c` safe to send (pure: no output).
SafeCommand limitCommand(const vpColVector &T_c, const VelocityLimits &limits);

/// limitCommand() with its messages: one warning line on stderr at the first
/// saturation (the log's `saturated` column marks every one), a count for the summary.
class CommandGuard {
 public:
  explicit CommandGuard(const VelocityLimits &limits) : limits_(limits) {}
  SafeCommand check(int iteration, const vpColVector &T_c);
  int saturatedCount() const { return saturated_count_; }
  /// The reason a non-finite command stopped the loop ("" when none did).
  const std::string &stopReason() const { return stop_reason_; }

 private:
  VelocityLimits limits_;
  int saturated_count_ = 0;
  std::string stop_reason_;
};

}  // namespace primservo
