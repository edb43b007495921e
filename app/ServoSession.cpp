#include "ServoSession.h"

#include <cmath>
#include <cstdio>

#include <visp3/core/vpMath.h>

#include "DesiredFeatures.h"
#include "LinkageCommand.h"

namespace primservo {
namespace {

/// The feature's name without the "k:" primitive prefix.
std::string baseName(const std::string &name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

}  // namespace

ServoSession::ServoSession(const Task &task) : task_(task), features_(makeFeatureStack(task.scene)) {
  names_ = features_.names();
  // Depth from the image and the known sizes only matters to a current interaction matrix.
  for (auto &block : features_.blocks) block->setCurrentDepthNeeded(task.control.interaction != InteractionMode::Desired);
  setDesiredFeatures(task, features_);
  features_.addTo(function_);
  function_.setLambda(task.control.lambda);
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
  for (const auto &primitive : task.scene) {
    try {
      trackers_.push_back(makeTracker(primitive, task.tracker, task.camera.pinhole()));
    } catch (const std::invalid_argument &error) {
      throw ConfigError(task.source, "scene", error.what());
    }
  }
}

void ServoSession::initTrackers(const vpImage<unsigned char> &I, const std::vector<TrackerSeed> &seeds) {
  for (size_t k = 0; k < trackers_.size(); ++k) reinitTracker(k, I, seeds.at(k));
  updateFeatures();
}

void ServoSession::reinitTracker(size_t primitive, const vpImage<unsigned char> &I, const TrackerSeed &seed) {
  trackers_.at(primitive)->init(I, seed);
  if (!seed.ordered) features_.blocks.at(primitive)->matchOnNextUpdate();
  restarted();
}

void ServoSession::restarted() {
  // A (re)initialisation may move the features as far as it likes: no jump
  // check on the next update, and the target-motion estimate starts again.
  fresh_ = true;
  predicted_.clear();
  if (estimator_) estimator_->reset();
}

void ServoSession::track(const vpImage<unsigned char> &I) {
  for (auto &tracker : trackers_) tracker->track(I);
  updateFeatures();
}

void ServoSession::updateFeatures() {
  // Against the motion the applied velocity predicts (simulate), else against the previous frame.
  const std::vector<double> previous = motion_known_ && !predicted_.empty() ? predicted_ : features_.current();
  try {
    for (size_t k = 0; k < trackers_.size(); ++k) features_.blocks[k]->setCurrentFromImage(trackers_[k]->measurement());
  } catch (const std::exception &error) {
    // A degenerate measurement (coincident limbs, a flat ellipse) is a loss, not a crash.
    throw TrackingLost(std::string("the tracked image is degenerate: ") + error.what());
  }
  if (!fresh_) checkJump(previous, features_.current());
  fresh_ = false;
}

void ServoSession::checkJump(const std::vector<double> &previous, const std::vector<double> &now) const {
  const auto &names = names_;
  const double px = task_.camera.cam.get_px();
  for (size_t i = 0; i < now.size(); ++i) {
    const std::string name = baseName(names[i]);
    const double change = std::fabs(now[i] - previous[i]);
    double limit;
    if (name.rfind("theta", 0) == 0) {
      limit = vpMath::rad(task_.tracker.max_jump_deg);
    } else if (name == "mu" || name.rfind("n", 0) == 0) {
      // moments: relative; n11 (0 for a circle) at the scale of n20 and n02 beside it
      limit = 0.5 * (name == "n11" ? std::sqrt(std::fabs(previous[i - 1] * previous[i + 1])) : std::fabs(previous[i]));
    } else {
      limit = task_.tracker.max_jump_px / px;  // rho, x, y, xc, yc: normalised units
    }
    if (change > limit && std::isfinite(previous[i])) {
      char text[160];
      std::snprintf(text, sizeof text, "feature %s jumped by %.4g (limit %.4g) with no motion to explain it",
                    names[i].c_str(), change, limit);
      throw TrackingLost(text);
    }
  }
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
  // First-order prediction of the next features: s + L T_c dt (eq. 3).
  const vpColVector s_dot = function_.L() * v;
  predicted_ = features_.current();
  for (size_t i = 0; i < predicted_.size(); ++i) predicted_[i] += s_dot[i] * task_.control.dt;
}

double ServoSession::errorNorm() const {
  // s − s_d of the last control(), as the features compute it (line angles wrapped).
  return function_.error().frobeniusNorm();
}

void ServoSession::draw(vpImage<vpRGBa> &I) const {
  for (const auto &tracker : trackers_) tracker->draw(I);
}

}  // namespace primservo
