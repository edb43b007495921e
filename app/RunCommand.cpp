#include "Commands.h"
#include <stdexcept>
namespace primservo {
int runRecorded(const RunOptions &) { throw std::runtime_error("run: not implemented yet"); }
}  // namespace primservo
