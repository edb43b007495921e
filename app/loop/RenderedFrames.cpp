#include "RenderedFrames.h"

#include <visp3/core/vpImageConvert.h>

#include "DesiredFeatures.h"

namespace primservo {
namespace {

std::array<double, 6> poseVector(const vpHomogeneousMatrix &oMc) {
  const vpTranslationVector t = oMc.getTranslationVector();
  const vpThetaUVector tu = oMc.getThetaUVector();
  return {t[0], t[1], t[2], tu[0], tu[1], tu[2]};
}

}  // namespace

RenderedFrames::RenderedFrames(const Task &task, ServoSession &session, bool geometric)
    : task_(task), session_(session), geometric_(geometric),
      camera_(task.render.camera ? *task.render.camera : task.camera),
      world_(task.render.scene.empty() ? task.scene : task.render.scene), truth_(makeFeatureStack(world_)),
      sensed_world_(makeFeatureStack(world_)),
      geometric_measurement_(sensed_world_, task.render.settings.feature_noise, task.render.settings.seed),
      robot_(task.control.dt) {
  if (!geometric_) renderer_.emplace(world_, camera_.cam, camera_.width, camera_.height, task.render.settings);
  setDesiredFeatures(task, truth_);  // only as the reference the ground truth is aligned with
  setDesiredFeatures(task, sensed_world_);
  robot_.setPosition(task.cMo->inverse());  // the object frame is the world frame
  // LoopSafety keeps every command within these: the camera never has to saturate again.
  robot_.setMaxTranslationVelocity(task.control.max_velocity.translation);
  robot_.setMaxRotationVelocity(task.control.max_velocity.rotation);
}

bool RenderedFrames::next(vpImage<unsigned char> &I, LogRow &row) {
  if (next_iteration_ >= task_.control.iterations) return false;
  const int k = next_iteration_++;
  cMo_ = robot_.position().inverse();  // cMw: the world is the object's frame at k = 0
  if (task_.target && k >= task_.target->from) cMo_ = cMo_ * task_.target->wMo((k - task_.target->from) * task_.control.dt);
  if (!geometric_) {
    const auto start = Clock::now();
    renderer_->render(cMo_, I);
    render_times_.add(microsecondsSince(start));
  }
  row.iteration = k;
  row.t = k * task_.control.dt;
  row.oMc = poseVector(cMo_.inverse());
  return true;
}

void RenderedFrames::measure(const vpImage<unsigned char> &I, const LogRow &row) {
  if (geometric_) {
    session_.measure(geometric_measurement_.measure(cMo_));
  } else if (row.iteration == 0) {
    std::vector<TrackerSeed> seeds;
    for (const auto &primitive : world_)
      seeds.push_back(seedFromGeometry(primitive, cMo_, camera_.cam, camera_.width, camera_.height));
    session_.initTrackers(I, seeds);
  } else {
    session_.track(I);
  }
}

void RenderedFrames::lost(const TrackingLost &lost, const vpImage<unsigned char> &, const LogRow &row,
                          RunOutcome &outcome) {
  outcome.lost(row.iteration, lost.what());
  robot_.setVelocity(vpColVector(6, 0.0));
}

void RenderedFrames::saveFrame(const vpImage<unsigned char> &I, const LogRow &row) {
  if (geometric_ || !frames_ || !frames_->wants(row.iteration)) return;
  vpImage<vpRGBa> annotated;
  vpImageConvert::convert(I, annotated);
  session_.draw(annotated);
  frames_->write(row.iteration, annotated);
}

void RenderedFrames::summarise(nlohmann::json &summary, const LoopTimes &times) const {
  summary["timing_us"] = {{"render", render_times_.summary()}, {"track", times.track.summary()},
                          {"control", times.control.summary()}, {"log", times.log.summary()}};
  summary["geometric"] = geometric_;
}

}  // namespace primservo
