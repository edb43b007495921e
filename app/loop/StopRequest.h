#pragma once
// SIGINT and SIGTERM during a run: the handler only raises a flag; the loop
// reads it after the current row, sends zero velocity as its last command,
// writes summary.json with `interrupted: true` and exits 128 + the signal
// (130 for SIGINT, 143 for SIGTERM). A second signal ends the process at once.

#include <string>

namespace primservo {

class StopRequest {
 public:
  /// Installs the handlers for as long as the object lives (one run).
  StopRequest();
  ~StopRequest();
  StopRequest(const StopRequest &) = delete;
  StopRequest &operator=(const StopRequest &) = delete;

  /// True once SIGINT or SIGTERM arrived.
  static bool requested();
  /// The signal that arrived (0: none).
  static int signalNumber();
  /// "SIGINT", "SIGTERM".
  static std::string signalName();
  /// The exit status of an interrupted run: 128 + the signal.
  static int exitStatus() { return 128 + signalNumber(); }
  /// Forgets a request (tests that run several loops in one process).
  static void clear();
};

}  // namespace primservo
