#pragma once
// run's frames: a recorded sequence read frame by frame (open loop: nothing
// moves). The first frame starts the trackers, from the task's init points
// or by detection; after a loss the next frames re-detect the primitive
// where its motion says it is, within tracker.redetect_frames (a loss in the
// first frame after a start is re-detected in its own frame first).

#include <optional>
#include <vector>

#include "FrameSource.h"
#include "FrameWriter.h"
#include "ImageSource.h"
#include "Overlay.h"
#include "RunMessages.h"
#include "RunOptions.h"
#include "ServoSession.h"
#include "Task.h"

namespace primservo {

class RecordedFrames : public FrameSource {
 public:
  RecordedFrames(const Task &task, ServoSession &session, ImageSource &images, const RunOptions &options,
                 FrameWriter &frames, RunMessages &messages);

  int expectedRows() const override { return images_.count(); }
  bool next(vpImage<unsigned char> &I, LogRow &row) override;
  void measure(const vpImage<unsigned char> &I, const LogRow &row) override;
  void lost(const TrackingLost &lost, const vpImage<unsigned char> &I, const LogRow &row, RunOutcome &outcome) override;
  bool retry(const TrackingLost &lost, const LogRow &row, RunOutcome &outcome) override;
  void saveFrame(const vpImage<unsigned char> &I, const LogRow &row) override;
  bool recordsApplied() const override { return false; }
  void end(RunOutcome &outcome) override;
  void summarise(nlohmann::json &summary, const LoopTimes &times) const override;

 private:
  /// Starts (or, after a loss, restarts) the trackers from init points or detection.
  void initialise(const vpImage<unsigned char> &I, int k, bool redetect);
  /// After `lost` in this frame, the primitives detected again in it near
  /// their prediction; false (nothing on record) when detection fails.
  bool redetectInSameFrame(const vpImage<unsigned char> &I, int k, const TrackingLost &lost);
  /// The frame with what this frame's start drew and the overlay of the session.
  void annotate(const vpImage<unsigned char> &I, vpImage<vpRGBa> &annotated, const OverlayStatus &status,
                bool tracked_primitives) const;

  const Task &task_;
  ServoSession &session_;
  ImageSource &images_;
  const RunOptions &options_;
  FrameWriter &frames_;
  RunMessages &messages_;
  std::optional<Undistortion> undistortion_;

  long frame_ = 0;                 ///< this row's frame number
  int frames_read_ = 0;
  bool initialised_ = false;       ///< the trackers have started once (else this frame starts them)
  int lost_frames_ = 0;            ///< frames since the loss, without re-detection (0: tracking)
  bool first_loss_ = false;        ///< this row's loss is the first of its run of lost frames
  int tracked_since_start_ = 0;    ///< frames tracked since the last (re)initialisation
  std::vector<TrackerSeed> seeds_;  ///< of this frame's detection or initialisation, for drawing
  std::vector<std::optional<ImageMeasurement>> predictions_;  ///< where this frame's primitives were expected
  nlohmann::json detected_ = nlohmann::json::array(), losses_ = nlohmann::json::array();
  nlohmann::json reinitialised_ = nlohmann::json::array();
  StageTimes read_times_;
};

}  // namespace primservo
