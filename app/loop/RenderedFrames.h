#pragma once
// simulate's frames: each one rendered from the simulated camera's pose (or,
// with --geometric, the features measured from the geometry instead), the
// trackers started from the geometry, and the camera moved by every command
// it is sent; the ground truth of each row comes from the true geometry.

#include <optional>
#include <vector>

#include "FeatureBlocks.h"
#include "FrameSource.h"
#include "FrameWriter.h"
#include "GeometricMeasurement.h"
#include "Renderer.h"
#include "ServoSession.h"
#include "SimulatedCamera.h"
#include "Task.h"

namespace primservo {

class RenderedFrames : public FrameSource {
 public:
  /// The simulated world: the task's scene and camera unless render.scene /
  /// render.camera perturb them (the controller keeps the task's model).
  RenderedFrames(const Task &task, ServoSession &session, bool geometric);
  /// Where annotated frames go (after the output folder is made).
  void setFrameWriter(FrameWriter &frames) { frames_ = &frames; }

  int expectedRows() const override { return task_.control.iterations; }
  bool next(vpImage<unsigned char> &I, LogRow &row) override;
  void measure(const vpImage<unsigned char> &I, const LogRow &row) override;
  void complete(LogRow &row) override { row.ground_truth = truth_.fromGeometry(cMo_); }
  void lost(const TrackingLost &lost, const vpImage<unsigned char> &I, const LogRow &row, RunOutcome &outcome) override;
  bool retry(const TrackingLost &, const LogRow &, RunOutcome &) override { return false; }  // stop (exit 3)
  void saveFrame(const vpImage<unsigned char> &I, const LogRow &row) override;
  void apply(const vpColVector &applied) override { robot_.setVelocity(applied); }
  bool recordsApplied() const override { return true; }
  const vpHomogeneousMatrix *truePose() const override { return &cMo_; }
  void summarise(nlohmann::json &summary, const LoopTimes &times) const override;

 private:
  const Task &task_;
  ServoSession &session_;
  bool geometric_;
  const CameraSpec &camera_;             ///< of the simulated world
  const std::vector<Primitive> &world_;  ///< its scene
  std::optional<Renderer> renderer_;
  FeatureStack truth_;          ///< the ground truth, aligned with s_d
  FeatureStack sensed_world_;   ///< --geometric's own copy (the ground truth stays exact)
  GeometricMeasurement geometric_measurement_;
  SimulatedCamera robot_;
  FrameWriter *frames_ = nullptr;
  int next_iteration_ = 0;
  vpHomogeneousMatrix cMo_;  ///< the true pose of this row's frame
  StageTimes render_times_;
};

}  // namespace primservo
