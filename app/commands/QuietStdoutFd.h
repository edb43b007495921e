#pragma once
// While alive, file descriptor 1 points to /dev/null: what libraries print
// through C stdio (ViSP's "Degenerate case: the image of the straight line is
// a point!") cannot reach stdout, which is for results only. std::cout's own
// buffer is not touched, so results printed after it ends are unaffected.

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace primservo {

class QuietStdoutFd {
 public:
  QuietStdoutFd() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdoutFd() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  QuietStdoutFd(const QuietStdoutFd &) = delete;
  QuietStdoutFd &operator=(const QuietStdoutFd &) = delete;

 private:
  int saved_ = -1;
};

}  // namespace primservo
