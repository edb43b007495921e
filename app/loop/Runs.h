#pragma once
// simulate and run as library calls: the task loaded and checked, the output
// folder made, the servo loop (ServoLoop.h) driven over rendered or recorded
// frames. The command line (app/commands) and the Python module
// (python/bindings/Commands.cpp) both call these, each with its own
// RunMessages, and turn the outcome into an exit status with finishRun().

#include "RunMessages.h"
#include "RunOptions.h"
#include "RunOutcome.h"

namespace primservo {

/// The closed loop on rendered images (or on the geometry, options.geometric).
/// Throws ConfigError for bad input (before anything is written).
RunOutcome simulateTask(const SimulateOptions &options, RunMessages &messages);

/// The trackers and the control law on a recorded sequence, open loop.
RunOutcome runOnImages(const RunOptions &options, RunMessages &messages);

/// What finishRun() says after "tracking lost at iteration N" for run.
inline const char *kRecordedLossDetail = " and not recovered";

}  // namespace primservo
