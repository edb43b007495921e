#pragma once
// The state of one servoing run (the "data" beside the immutable Task): the
// features, the trackers, the task function and the secondary schedule.
// simulate and run both drive it: image in, camera velocity out.

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include "FeatureBlocks.h"
#include "Task.h"
#include "Tracking.h"
#include "visp_ext/Linkage.h"
#include "visp_ext/TargetMotionEstimator.h"
#include "visp_ext/TaskFunction.h"
#include "visp_ext/TrajectoryTracking.h"

namespace primservo {

class ServoSession {
 public:
  /// Builds s_d, the task function (λ, interaction, W) and the schedule's
  /// weights. Throws ConfigError for what the task file got wrong.
  explicit ServoSession(const Task &task);
  ServoSession(const ServoSession &) = delete;
  ServoSession &operator=(const ServoSession &) = delete;

  /// Starts the trackers on the first image, one seed per primitive.
  void initTrackers(const vpImage<unsigned char> &I, const std::vector<TrackerSeed> &seeds);
  /// Restarts the tracker of one primitive (re-detection after a loss).
  void reinitTracker(size_t primitive, const vpImage<unsigned char> &I, const TrackerSeed &seed);
  /// Tracks every primitive into I and updates s. Throws TrackingLost.
  void track(const vpImage<unsigned char> &I);
  /// Updates s from the trackers as they are now (after reinitTracker()). Throws
  /// TrackingLost on a jump, except right after a (re)initialisation.
  void updateFeatures();
  /// Updates s from measurements given in place of the trackers' (simulate
  /// --geometric), one per primitive, with the same checks.
  void measure(const std::vector<ImageMeasurement> &measurements);

  /// T_c at an iteration (eq. 12) with the secondary schedule's terms.
  vpColVector control(int iteration);
  /// Tells the schedule (and the jump check) the velocity applied over dt.
  void applied(int iteration, const vpColVector &v);

  /// When the camera's motion is known (simulate) a jump is measured against
  /// the motion it predicts, else against the previous features.
  void setMotionKnown(bool known) { motion_known_ = known; }

  const std::vector<std::string> &featureNames() const { return names_; }
  std::vector<double> s() const { return features_.current(); }
  std::vector<double> s_d() const { return features_.desired(); }
  /// ‖s − s_d‖ of the last control().
  double errorNorm() const;
  std::vector<double> groundTruth(const vpHomogeneousMatrix &cMo) { return features_.fromGeometry(cMo); }
  const LinkageAnalysis &linkage() const { return linkage_; }
  std::string phase(int iteration) const { return schedule_.phase(iteration); }
  void draw(vpImage<vpRGBa> &I) const;

 private:
  void checkJump(const std::vector<double> &previous, const std::vector<double> &now) const;
  void restarted();

  const Task &task_;
  FeatureStack features_;
  std::vector<std::string> names_;
  TaskFunction function_;
  TrajectorySchedule schedule_;
  LinkageAnalysis linkage_;
  std::vector<std::unique_ptr<PrimitiveTracker>> trackers_;
  bool motion_known_ = false;
  bool fresh_ = true;  ///< trackers just (re)started: the next update is not a jump
  std::vector<double> predicted_;  ///< s expected at the next image (simulate)
  std::optional<TargetMotionEstimator> estimator_;
  vpColVector camera_rate_;  ///< W L⁺ L T_c of the velocity last applied
};

}  // namespace primservo
