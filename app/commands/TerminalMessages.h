#pragma once
// The command line's RunMessages: the progress line (Progress.h) and notes
// on stderr, both off with --quiet.

#include <optional>

#include "Progress.h"
#include "RunMessages.h"

namespace primservo {

class TerminalMessages : public RunMessages {
 public:
  explicit TerminalMessages(bool quiet) : quiet_(quiet) {}
  void begin(const std::string &label, int rows) override { progress_.emplace(label, rows, quiet_); }
  void progress(int iteration, double err_norm, const std::string &phase) override {
    if (progress_) progress_->update(iteration, err_norm, phase);
  }
  void note(const std::string &line) override;
  void end() override {
    if (progress_) progress_->finish();
  }

 private:
  bool quiet_;
  std::optional<Progress> progress_;
};

}  // namespace primservo
