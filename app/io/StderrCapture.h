#pragma once
// Holds back what libraries print on stderr (libpng's "Read Error",
// GStreamer's and FFmpeg's warnings) while a frame is read: a bad frame
// becomes one error line that quotes them, a good one prints nothing.

#include <cctype>
#include <cstdio>
#include <iostream>
#include <string>

#include <unistd.h>

namespace primservo {

class StderrCapture {
 public:
  StderrCapture() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
  }
  ~StderrCapture() { restore(); }
  /// Restores stderr and returns the first non-empty line printed meanwhile.
  std::string restore() {
    if (saved_ < 0) return text_;
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
    std::rewind(file_);
    char line[512];
    while (text_.empty() && std::fgets(line, sizeof line, file_)) {
      text_ = line;
      while (!text_.empty() && std::isspace(static_cast<unsigned char>(text_.back()))) text_.pop_back();
    }
    std::fclose(file_);
    file_ = nullptr;
    return text_;
  }

 private:
  std::FILE *file_ = nullptr;
  int saved_ = -1;
  std::string text_;
};

/// `message`, with what the library printed when it printed something.
inline std::string withDetail(const std::string &message, const std::string &printed) {
  return printed.empty() ? message : message + "; the library said: " + printed;
}

}  // namespace primservo
