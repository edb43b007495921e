#include "ServoSession.h"

#include <cmath>
#include <cstdio>

#include <visp3/core/vpMath.h>

#include "DesiredFeatures.h"
#include "LinkageCommand.h"

namespace primservo {

ServoSession::ServoSession(const Task &task) : task_(task), features_(makeFeatureStack(task.scene)) {
  names_ = features_.names();
  // Depth from the image and the known sizes only matters to a current interaction matrix.
  for (auto &block : features_.blocks) block->setCurrentDepthNeeded(task.control.interaction != InteractionMode::Desired);
  setDesiredFeatures(task, features_);
  features_.addTo(function_);
  function_.setLambda(task.control.lambda);
  if (const auto &g = task.control.adaptive_lambda) function_.setAdaptiveGain(vpAdaptiveGain((*g)[0], (*g)[1], (*g)[2]));
  function_.setInteractionMode(task.control.interaction);
  if (task.control.W) {
    function_.setW(*task.control.W);
    try {
      function_.validateW();
    } catch (const std::invalid_argument &error) {
      throw ConfigError(task.source, "control.W", error.what());
    }
  }
  linkage_ = analyseTaskLinkage(task, function_.desiredInteractionMatrix());
  schedule_ = TrajectorySchedule(task.secondary);
  try {
    schedule_.setWeights(function_.freeMotionProjector());
  } catch (const ConstrainedAxis &error) {
    throw ConfigError(task.source, "secondary[" + std::to_string(error.segment) + "].axis",
                      std::string(error.what()) + " (virtual linkage: " + linkage_.name + ")");
  }
  if (task.control.target_motion) estimator_.emplace(*task.control.target_motion);
  setMotionKnown(false);
  for (const auto &primitive : task.scene) {
    try {
      trackers_.push_back(makeTracker(primitive, task.tracker, task.camera.pinhole()));
    } catch (const std::invalid_argument &error) {
      throw ConfigError(task.source, "scene", error.what());
    }
  }
}

void ServoSession::setMotionKnown(bool known) {
  motion_known_ = known;
  motion_.assign(task_.scene.size(), PrimitiveMotion(task_.tracker, task_.camera.pinhole(), task_.control.dt, known));
  measured_.assign(task_.scene.size(), ImageMeasurement{});
  restart_motion_.assign(task_.scene.size(), true);
}

void ServoSession::initTrackers(const vpImage<unsigned char> &I, const std::vector<TrackerSeed> &seeds) {
  for (size_t k = 0; k < trackers_.size(); ++k) reinitTracker(k, I, seeds.at(k));
  restart_motion_.assign(trackers_.size(), true);
  updateFeatures();
}

void ServoSession::reinitTracker(size_t primitive, const vpImage<unsigned char> &I, const TrackerSeed &seed) {
  trackers_.at(primitive)->init(I, seed);
  if (!seed.ordered) features_.blocks.at(primitive)->matchOnNextUpdate();
  // The motion model starts again at the re-detected measurement: the jump
  // from where the prediction coasted to is not motion (taken as a rate, it
  // turned a lost edge of a box 5° a frame on mbt/cube, and the next
  // re-detection took another side of the box).
  restart_motion_.at(primitive) = true;
  restarted();
}

void ServoSession::restarted() {
  // The target-motion estimate starts again after a (re)initialisation.
  if (estimator_) estimator_->reset();
}

void ServoSession::track(const vpImage<unsigned char> &I) {
  for (size_t k = 0; k < trackers_.size(); ++k) {
    trackers_[k]->track(I, motion_[k].guide());
    // A measurement far from the prediction is another edge, not fast motion;
    // unless the tracker knows the primitive's look and this is it, where the
    // primitive was: the prediction overshot (the camera stopped or turned
    // back). Its look alone is not enough: an occluder's side crossing a line,
    // as bright, took the line 32° round onto it in one frame, logged tracked.
    const std::string what = trackers_.size() > 1 ? "scene[" + std::to_string(k) + "]" : "tracker";
    try {
      motion_[k].gate(trackers_[k]->measurement(), what);
    } catch (const TrackingLost &) {
      if (!trackers_[k]->looksLikeItself(I) || !motion_[k].acceptsAroundLast(trackers_[k]->measurement())) throw;
    }
    judgeJumpByLook(k, I, what);
  }
  updateFeatures();
}

// Beyond this many times max_jump_px of expected motion a frame, every
// measurement of a single line is judged by its look: the prediction may have
// drifted onto a look-alike itself (three hand-held line variants at --step 3
// went onto the bar beside the line within 10 px of a prediction already
// there). Judging slower frames too cost the real sheet edge 25 of its 57
// frames at --step 3 (its faint profile fails the look now and then).
constexpr double kFastMotionJumps = 1.5;

void ServoSession::judgeJumpByLook(size_t k, const vpImage<unsigned char> &I, const std::string &what) const {
  // A measurement the gate passes may still be a look-alike: the gate is as
  // wide as the motion it expects, and a hand-held camera's is wide (in the
  // first frame after a (re)start, with no rate known, any motion it makes).
  // A line farther than the gate's floor from where it was expected (from
  // where it was, in that first frame) must look like what was tracked: at
  // --step 3 hand-held lines moving 75 px a frame were logged on the bright
  // bar beside them, 74 px off.
  const ImageMeasurement &m = trackers_[k]->measurement();
  const bool first = motion_[k].rateUnknown();
  const double off = first ? motion_[k].movedPx(m) : motion_[k].offPredictionPx(m);
  const double speed = first ? 0 : motion_[k].predictedMotionPx();
  if (!(off > task_.tracker.max_jump_px) && !(speed > kFastMotionJumps * task_.tracker.max_jump_px)) return;
  const auto look = trackers_[k]->judgeLook(I);
  if (!look || *look) return;
  const std::string px = std::to_string(static_cast<int>(std::round(off)));
  throw TrackingLost(what + (first ? ": moved " + px + " px in the first frame after its start"
                                   : ": is " + px + " px from its prediction") +
                     " and does not look like what was tracked");
}

void ServoSession::coast() {
  for (auto &m : motion_) m.coast();
}

void ServoSession::updateFeatures() {
  std::vector<ImageMeasurement> measurements;
  for (const auto &tracker : trackers_) measurements.push_back(tracker->measurement());
  given_.clear();
  measure(measurements);
  given_.clear();
}

ImageMeasurement ServoSession::lastMeasurement(size_t primitive) const {
  return given_.empty() ? trackers_[primitive]->measurement() : given_[primitive];
}

void ServoSession::measure(const std::vector<ImageMeasurement> &measurements) {
  given_ = measurements;
  try {
    for (size_t k = 0; k < trackers_.size(); ++k) {
      const ImageMeasurement &m = measurements.at(k);
      features_.blocks[k]->setCurrentFromImage(m);
      if (restart_motion_[k]) {
        motion_[k].restart(m);
        measured_[k] = m;
        restart_motion_[k] = false;
      } else {
        measured_[k] = motion_[k].update(m);
      }
    }
  } catch (const TrackingLost &) {
    throw;
  } catch (const std::exception &error) {
    // A degenerate measurement (coincident limbs, a flat ellipse) is a loss, not a crash.
    throw TrackingLost(std::string("the tracked image is degenerate: ") + error.what());
  }
}

unsigned ServoSession::trackerRestarts() const {
  unsigned n = 0;
  for (const auto &t : trackers_) n += t->restarts();
  return n;
}

vpColVector ServoSession::control(int iteration) {
  const vpColVector &e1 = function_.computeE1();
  const vpColVector *de1_dt = nullptr;
  if (estimator_) {
    const vpColVector camera_rate = camera_rate_.getRows() == e1.getRows() ? camera_rate_ : vpColVector(e1.getRows(), 0.0);
    estimator_->update(e1, camera_rate, task_.control.dt);
    de1_dt = &estimator_->rate();
  }
  if (schedule_.empty()) return function_.controlLaw(nullptr, de1_dt);
  const SecondaryTerms terms = schedule_.terms(iteration, task_.control.dt);
  return function_.controlLaw(&terms, de1_dt);
}

void ServoSession::applied(int iteration, const vpColVector &v) {
  schedule_.advance(iteration, v, task_.control.dt);
  // Open loop (run) the camera does not follow v: all image motion is then
  // the target's, as far as the estimator can tell.
  if (estimator_) camera_rate_ = motion_known_ ? function_.e1RateFromCamera(v) : vpColVector(function_.e1().getRows(), 0.0);
  if (!motion_known_) return;
  // The image motion the camera's velocity causes in the next frame, L T_c dt (eq. 3),
  // at the current features with the depth from the image.
  for (size_t k = 0; k < trackers_.size(); ++k) {
    try {
      const ImageMeasurement last = lastMeasurement(k);
      std::vector<double> change = features_.blocks[k]->measurementRate(last, v);
      const ImageMeasurement aligned = alignToReference(last, measured_[k]);
      // measurementRate() speaks of the trackers' representation: follow any flip to the filter's.
      for (size_t l = 0; l < aligned.lines.size() && 2 * l < change.size(); ++l)
        if (aligned.lines[l].rho != last.lines[l].rho) change[2 * l] = -change[2 * l];
      for (auto &c : change) c *= task_.control.dt;
      motion_[k].addKnownChange(change);
    } catch (const std::exception &) {
      // No depth for this primitive now (degenerate image): its filter predicts alone.
    }
  }
}

double ServoSession::errorNorm() const {
  // s − s_d of the last control(), as the features compute it (line angles wrapped).
  return function_.error().frobeniusNorm();
}

void ServoSession::draw(vpImage<vpRGBa> &I) const {
  // Orange stands out on light and dark grey alike.
  for (const auto &tracker : trackers_) tracker->draw(I, vpColor::orange);
}

}  // namespace primservo
