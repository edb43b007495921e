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
#include "PrimitiveMotion.h"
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

  /// Starts the trackers on the first image, one seed per primitive; their
  /// motion is unknown.
  void initTrackers(const vpImage<unsigned char> &I, const std::vector<TrackerSeed> &seeds);
  /// Restarts the tracker of one primitive (re-detection after a loss); its
  /// motion model goes on.
  void reinitTracker(size_t primitive, const vpImage<unsigned char> &I, const TrackerSeed &seed);
  /// Tracks every primitive into I, searching around its prediction, and
  /// updates s. Throws TrackingLost (lost, or a measurement outside the gate).
  void track(const vpImage<unsigned char> &I);
  /// Updates s from the trackers as they are now (after reinitTracker()).
  void updateFeatures();
  /// Updates s from measurements given in place of the trackers' (simulate
  /// --geometric), one per primitive, through the same motion models.
  void measure(const std::vector<ImageMeasurement> &measurements);
  /// A frame without measurement (tracking lost): predictions go one frame on.
  void coast();
  /// The measurement expected in the next frame (nothing before the first one).
  std::optional<ImageMeasurement> predicted(size_t primitive) const { return motion_.at(primitive).predicted(); }
  /// The last measurement of the primitive that was accepted (before any loss), aligned to its motion model.
  const ImageMeasurement &lastTracked(size_t primitive) const { return measured_.at(primitive); }
  /// Standard deviation of the primitive's predicted position, pixels.
  double predictionSigmaPx(size_t primitive) const { return motion_.at(primitive).positionSigmaPx(); }
  size_t primitiveCount() const { return trackers_.size(); }
  /// Whether a re-detection candidate looks like the primitive its tracker followed (PrimitiveTracker::resembles).
  std::optional<bool> resembles(size_t primitive, const vpImage<unsigned char> &I, const TrackerSeed &candidate) const {
    return trackers_.at(primitive)->resembles(I, candidate);
  }
  bool knowsAppearance(size_t primitive) const { return trackers_.at(primitive)->knowsAppearance(); }
  /// Restarts of the trackers from their own refined fit, over the run.
  unsigned trackerRestarts() const;

  /// T_c at an iteration (eq. 12) with the secondary schedule's terms.
  vpColVector control(int iteration);
  /// Tells the schedule (and the jump check) the velocity applied over dt.
  void applied(int iteration, const vpColVector &v);

  /// When the camera's motion is known (simulate) it is fed to the motion
  /// filters through the interaction matrix (eq. 3); else (run) they predict
  /// from the image's recent motion alone. Call before initTrackers().
  void setMotionKnown(bool known);

  const std::vector<std::string> &featureNames() const { return names_; }
  std::vector<double> s() const { return features_.current(); }
  std::vector<double> s_d() const { return features_.desired(); }
  /// ‖s − s_d‖ of the last control().
  double errorNorm() const;
  std::vector<double> groundTruth(const vpHomogeneousMatrix &cMo) { return features_.fromGeometry(cMo); }
  const LinkageAnalysis &linkage() const { return linkage_; }
  std::string phase(int iteration) const { return schedule_.phase(iteration); }
  /// Draws the tracked primitives, their sites and (dashed) their predictions.
  void draw(vpImage<vpRGBa> &I) const;

 private:
  void restarted();
  /// Throws TrackingLost when primitive k's measurement, passed by the gate,
  /// lies farther than max_jump_px from where it was expected and its tracker
  /// judges that it does not look like what it followed.
  void judgeJumpByLook(size_t k, const vpImage<unsigned char> &I, const std::string &what) const;
  /// The last measurement of a primitive: its tracker's, or the one given to measure().
  ImageMeasurement lastMeasurement(size_t primitive) const;

  const Task &task_;
  FeatureStack features_;
  std::vector<std::string> names_;
  TaskFunction function_;
  TrajectorySchedule schedule_;
  LinkageAnalysis linkage_;
  std::vector<std::unique_ptr<PrimitiveTracker>> trackers_;
  bool motion_known_ = false;
  std::vector<PrimitiveMotion> motion_;       ///< one motion model per primitive
  std::vector<ImageMeasurement> measured_;   ///< the trackers' last measurements, aligned to their predictions
  std::vector<bool> restart_motion_;         ///< primitive whose motion starts again at the next update
  std::vector<ImageMeasurement> given_;      ///< measure()'s measurements, standing for the trackers' (--geometric)
  std::optional<TargetMotionEstimator> estimator_;
  vpColVector camera_rate_;  ///< W L⁺ L T_c of the velocity last applied
};

}  // namespace primservo
