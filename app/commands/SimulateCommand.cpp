// `primservo simulate`: the closed loop on rendered images (app/loop/Runs.h),
// its progress and outcome on the terminal.

#include "Commands.h"
#include "Runs.h"
#include "TerminalMessages.h"

namespace primservo {

int runSimulate(const SimulateOptions &options) {
  TerminalMessages messages(options.quiet);
  const RunOutcome outcome = simulateTask(options, messages);
  return finishRun(outcome, options.out_dir, options.quiet);
}

}  // namespace primservo
