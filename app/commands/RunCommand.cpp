// `primservo run`: the trackers and the control law on a recorded sequence
// (app/loop/Runs.h), open loop; its progress, detections and outcome on the terminal.

#include "Commands.h"
#include "Runs.h"
#include "TerminalMessages.h"

namespace primservo {

int runRecorded(const RunOptions &options) {
  TerminalMessages messages(options.quiet);
  const RunOutcome outcome = runOnImages(options, messages);
  return finishRun(outcome, options.out_dir, options.quiet, kRecordedLossDetail);
}

}  // namespace primservo
