#include "ServoLoop.h"

#include <cmath>

namespace primservo {
namespace {

/// The rows of the loop, until the source ends or the loop must stop.
void loop(FrameSource &source, const ServoLoopParts &parts, RunOutcome &outcome, LoopTimes &times) {
  const Task &task = parts.task;
  ServoSession &session = parts.session;
  LoopSafety safety(task.control.max_velocity);
  vpImage<unsigned char> I;
  while (true) {
    LogRow row;
    if (!source.next(I, row)) break;
    const int k = row.iteration;
    auto start = Clock::now();
    try {
      source.measure(I, row);
      times.track.add(microsecondsSince(start));
    } catch (const TrackingLost &lost) {
      // Zero velocity and the row marked untracked; the source says whether to go on.
      row.tracked = false;
      row.s = session.s();
      row.s_d = session.s_d();
      row.err_norm = NAN;
      source.complete(row);
      parts.log.write(row);
      outcome.untracked(k);
      source.lost(lost, I, row, outcome);
      if (safety.mustStop(outcome, k)) break;  // a signal meanwhile is reported too
      if (!source.retry(lost, row, outcome)) break;
      continue;
    }

    start = Clock::now();
    const vpColVector v = session.control(k);
    times.control.add(microsecondsSince(start));
    const SafeCommand command = safety.command(k, v, row);  // finite, within control.max_velocity

    row.err_norm = session.errorNorm();
    row.s = session.s();
    row.s_d = session.s_d();
    start = Clock::now();
    source.complete(row);
    parts.log.write(row);
    times.log.add(microsecondsSince(start));
    outcome.tracked(k, row.err_norm, task.control.convergence_threshold);
    source.saveFrame(I, row);
    parts.messages.progress(k, row.err_norm, session.phase(k));

    const vpColVector applied = command.appliedVector();
    source.apply(applied);
    session.applied(k, applied);
    outcome.record(k, row.s, row.s_d, source.recordsApplied() ? applied : v, source.truePose());
    if (safety.mustStop(command, outcome, k)) break;
  }
  source.end(outcome);
}

}  // namespace

RunOutcome runServoLoop(FrameSource &source, const ServoLoopParts &parts) {
  RunOutcome outcome;
  LoopTimes times;
  auto summary = [&](const std::string &failure) {
    nlohmann::json j = commonSummary(parts.task, parts.session, outcome, parts.mode, parts.task_path, failure);
    source.summarise(j, times);
    writeSummary(parts.out_dir, j);
  };
  parts.messages.begin(parts.mode, source.expectedRows());
  try {
    loop(source, parts, outcome, times);
  } catch (const std::exception &error) {
    parts.messages.end();
    summary(std::string("stopped by an error: ") + error.what());
    throw;
  }
  parts.messages.end();
  summary("");
  return outcome;
}

}  // namespace primservo
