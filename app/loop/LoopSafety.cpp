#include "LoopSafety.h"

namespace primservo {

SafeCommand LoopSafety::command(int iteration, const vpColVector &T_c, LogRow &row) {
  SafeCommand command = guard_.check(iteration, T_c);
  if (StopRequest::requested()) {
    command.applied = {};  // the last command of an interrupted run is zero
    command.saturated = false;
    command.stop = true;
  }
  row.v = command.applied;
  row.v_cmd = command.commanded;
  row.saturated = command.saturated;
  return command;
}

bool LoopSafety::mustStop(const SafeCommand &command, RunOutcome &outcome, int iteration) {
  outcome.saturated_count = guard_.saturatedCount();
  if (!command.finite) {
    outcome.commandStopped(iteration, guard_.stopReason());
    return true;
  }
  // A signal that came after this row's command was chosen waits for the next
  // row: the last row of an interrupted run always sends zero.
  if (!command.stop) return false;
  return mustStop(outcome, iteration);
}

bool LoopSafety::mustStop(RunOutcome &outcome, int /*iteration*/) {
  if (!StopRequest::requested()) return false;
  outcome.interrupted(StopRequest::signalName(), StopRequest::exitStatus());
  return true;
}

}  // namespace primservo
