#pragma once
// One line of progress on the terminal (stderr): iteration, ‖s − s_d‖, phase.

#include <string>

namespace primservo {

class Progress {
 public:
  Progress(std::string label, int total, bool quiet);
  void update(int iteration, double err_norm, const std::string &phase);
  void finish();

 private:
  std::string label_;
  int total_;
  bool quiet_;
  bool tty_;
  bool open_ = false;
};

}  // namespace primservo
