#include "Commands.h"
#include <stdexcept>
namespace primservo {
int runSimulate(const SimulateOptions &) { throw std::runtime_error("simulate: not implemented yet"); }
int runRecorded(const RunOptions &) { throw std::runtime_error("run: not implemented yet"); }
}  // namespace primservo
