#pragma once
// Loop safety as simulate and run call it, in two steps per iteration: the
// command of the row (T_c made safe, zero once a stop is requested), then,
// after the row is logged, whether the loop must end (a non-finite T_c: exit
// 3; SIGINT/SIGTERM: exit 130/143). ARCHITECTURE.md, "Loop safety".

#include <visp3/core/vpColVector.h>

#include "CommandSafety.h"
#include "RunLog.h"
#include "RunOutcome.h"
#include "StopRequest.h"

namespace primservo {

class LoopSafety {
 public:
  explicit LoopSafety(const VelocityLimits &limits) : guard_(limits) {}

  /// The velocity to send at `iteration` for the control law's `T_c`; fills
  /// the row's v (sent), v_cmd (commanded) and saturated.
  SafeCommand command(int iteration, const vpColVector &T_c, LogRow &row);
  /// After the row is logged: true when the loop must stop now; `outcome` says why.
  bool mustStop(const SafeCommand &command, RunOutcome &outcome, int iteration);
  /// The same for a row that already sent zero velocity (a tracking loss).
  bool mustStop(RunOutcome &outcome, int iteration);

 private:
  CommandGuard guard_;
  StopRequest signals_;
};

}  // namespace primservo
