#include "TerminalMessages.h"

#include <iostream>

namespace primservo {

void TerminalMessages::note(const std::string &line) {
  if (!quiet_) std::cerr << "primservo: " << line << "\n";
}

}  // namespace primservo
