#pragma once
// The servo loop of simulate and run, once: per frame of a FrameSource,
// measure s (track, or start the trackers), compute T_c (eq. 12) and make it
// safe (LoopSafety), log the row, apply the command; a loss logs an
// untracked row with zero velocity and lets the source decide whether the
// loop goes on. summary.json is written at the end, and also when an error
// stops the loop (before the error goes on to the caller).

#include <string>

#include "FrameSource.h"
#include "LoopSafety.h"
#include "RunLog.h"
#include "RunMessages.h"
#include "RunOutcome.h"
#include "ServoSession.h"
#include "Task.h"

namespace primservo {

/// What one run is made of besides its frame source.
struct ServoLoopParts {
  const Task &task;
  ServoSession &session;
  RunLog &log;
  RunMessages &messages;
  std::string mode;       ///< "simulate" or "run" (summary.json, progress line)
  std::string task_path;  ///< as given (summary.json)
  std::string out_dir;
};

/// Runs the loop to the end of `source` (or to a stop) and returns how it went.
RunOutcome runServoLoop(FrameSource &source, const ServoLoopParts &parts);

}  // namespace primservo
