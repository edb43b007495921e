#pragma once
// What a run tells a person while it goes: a progress line per iteration and
// notes (a primitive detected, a loss being recovered). The loop only
// reports them here; the command line prints them (TerminalMessages.h, in
// app/commands), the Python module keeps quiet (this base class says nothing).

#include <string>

namespace primservo {

class RunMessages {
 public:
  virtual ~RunMessages() = default;
  /// The run begins: its label ("simulate", "run") and how many rows it expects.
  virtual void begin(const std::string &label, int rows) { (void)label, (void)rows; }
  /// One row done: its iteration, ‖s − s_d‖ and the secondary schedule's phase.
  virtual void progress(int iteration, double err_norm, const std::string &phase) {
    (void)iteration, (void)err_norm, (void)phase;
  }
  /// One line about the run, without the "primservo: " prefix and the newline.
  virtual void note(const std::string &line) { (void)line; }
  /// The run ended, or an error stopped it: an open progress line is closed.
  virtual void end() {}
};

}  // namespace primservo
