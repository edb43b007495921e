#include "Progress.h"

#include <cstdio>

#include <unistd.h>

namespace primservo {

Progress::Progress(std::string label, int total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}

void Progress::update(int iteration, double err_norm, const std::string &phase) {
  if (quiet_) return;
  // On a terminal the line is rewritten in place; in a log, one line every 50 iterations.
  const int every = tty_ ? 5 : 50;
  if (iteration % every != 0 && iteration != total_ - 1) return;
  // Iterations done out of the total: the last line reads total/total.
  std::fprintf(stderr, "%s[%s] iteration %d/%d  |s - s_d| %.3e  %s%s", tty_ ? "\r" : "", label_.c_str(),
               iteration + 1, total_, err_norm, phase.c_str(), tty_ ? "        " : "\n");
  std::fflush(stderr);
  open_ = tty_;
}

void Progress::finish() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

}  // namespace primservo
