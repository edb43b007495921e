#pragma once
// Where the servo loop's frames come from, and what simulate and run do
// differently around the loop's one skeleton (ServoLoop.h): RenderedFrames
// renders each frame from the simulated camera's pose (simulate),
// RecordedFrames reads a recorded sequence (run).

#include <nlohmann/json.hpp>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include "RunLog.h"
#include "RunOutcome.h"
#include "Tracking.h"

namespace primservo {

/// The loop's own stage times, for the summary's timing_us.
struct LoopTimes {
  StageTimes track, control, log;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  /// How many rows the run expects (the progress line's total).
  virtual int expectedRows() const = 0;
  /// The next frame into I, and the row's iteration and t (and the camera's
  /// pose, when known). False when there is no frame left.
  virtual bool next(vpImage<unsigned char> &I, LogRow &row) = 0;
  /// Measures s in I: starts, tracks or re-detects the session's trackers.
  /// Throws TrackingLost.
  virtual void measure(const vpImage<unsigned char> &I, const LogRow &row) = 0;
  /// Fills what a row holds beside s, s_d and T_c (the ground truth in simulate).
  virtual void complete(LogRow &row) { (void)row; }

  /// After the untracked row of a loss was logged: what the loss does to the
  /// camera, the session and the outputs.
  virtual void lost(const TrackingLost &lost, const vpImage<unsigned char> &I, const LogRow &row,
                    RunOutcome &outcome) = 0;
  /// Whether the loop goes on to the next frame after that loss (a stop
  /// request has been checked already).
  virtual bool retry(const TrackingLost &lost, const LogRow &row, RunOutcome &outcome) = 0;

  /// Writes the annotated frame of a tracked row, when the frame writer wants it.
  virtual void saveFrame(const vpImage<unsigned char> &I, const LogRow &row) = 0;
  /// The command applied over dt (simulate: the camera moves).
  virtual void apply(const vpColVector &applied) { (void)applied; }
  /// What RunOutcome::record() judges: the velocity applied (true) or the one
  /// the control law commanded (false), and the true pose cMo when it is known.
  virtual bool recordsApplied() const = 0;
  virtual const vpHomogeneousMatrix *truePose() const { return nullptr; }

  /// After the last row, unless an error stopped the loop.
  virtual void end(RunOutcome &outcome) { (void)outcome; }
  /// Its keys of summary.json, timing_us included.
  virtual void summarise(nlohmann::json &summary, const LoopTimes &times) const = 0;
};

}  // namespace primservo
