#pragma once
// What simulate and run both keep track of to summarise a run (convergence,
// loss), the summary.json keys they share, and how a run ends on the terminal.

#include <chrono>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ConvergenceCriteria.h"
#include "ServoSession.h"
#include "Task.h"

namespace primservo {

using Clock = std::chrono::steady_clock;

inline double microsecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

struct RunOutcome {
  int iterations_done = 0;
  std::optional<int> convergence_iteration;
  std::optional<int> lost_at;
  double final_err = NAN;
  std::string reason;
  RunHistory history;  ///< what the criteria of ConvergenceCriteria.h judge

  /// Records a tracked iteration for the criteria: s, s_d, the velocity applied
  /// (simulate) or commanded (run), and the true pose cMo when it is known.
  void record(int iteration, const std::vector<double> &s, const std::vector<double> &s_d, const vpColVector &v,
              const vpHomogeneousMatrix *cMo = nullptr);

  /// Accounts for a tracked iteration and its ‖s − s_d‖.
  void tracked(int iteration, double err_norm, double convergence_threshold);
  /// Accounts for an iteration without features (tracking lost there).
  void untracked(int iteration) { iterations_done = iteration + 1; }
  void lost(int iteration, const std::string &why) {
    lost_at = iteration;
    reason = why;
  }

  // Loop safety (CommandSafety.h, StopRequest.h).
  std::optional<int> command_stopped_at;  ///< a non-finite T_c stopped the loop here (exit 3)
  std::string interrupted_by;             ///< "SIGINT" / "SIGTERM" when a signal ended the run
  int interrupt_status = 0;               ///< its exit status (130, 143)
  int saturated_count = 0;                ///< iterations whose command was scaled down to control.max_velocity
  void commandStopped(int iteration, const std::string &why) {
    command_stopped_at = iteration;
    reason = why;
  }
  void interrupted(const std::string &signal_name, int exit_status) {
    interrupted_by = signal_name;
    interrupt_status = exit_status;
    reason = "interrupted by " + signal_name;
  }
  /// The loop ended early for a reason of its own (loss, non-finite command, signal).
  bool stoppedEarly() const { return lost_at || command_stopped_at || !interrupted_by.empty(); }
};

/// The summary.json keys of ARCHITECTURE.md common to both modes; `failure`
/// replaces the reason when the run was stopped by an error.
nlohmann::json commonSummary(const Task &task, const ServoSession &session, const RunOutcome &outcome,
                             const std::string &mode, const std::string &task_path, const std::string &failure);

/// Says where the outputs are (unless quiet), reports a loss, and returns the exit status.
int finishRun(const RunOutcome &outcome, const std::string &out_dir, bool quiet, const std::string &loss_detail = "");

}  // namespace primservo
