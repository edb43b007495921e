// `primservo simulate`: the closed loop on rendered images. Each iteration
// renders the scene from the camera's pose, tracks it, computes T_c with the
// task function and lets the simulated camera integrate it over dt.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>


#include <visp3/core/vpImageConvert.h>

#include "Cli.h"
#include "Commands.h"
#include "DesiredFeatures.h"
#include "FrameWriter.h"
#include "FeatureBlocks.h"
#include "GeometricMeasurement.h"
#include "LoopSafety.h"
#include "OutputFolder.h"
#include "Progress.h"
#include "Renderer.h"
#include "RunLog.h"
#include "RunOutcome.h"
#include "ServoSession.h"
#include "SimulatedCamera.h"
#include "Task.h"

namespace primservo {
namespace {

std::array<double, 6> poseVector(const vpHomogeneousMatrix &oMc) {
  const vpTranslationVector t = oMc.getTranslationVector();
  const vpThetaUVector tu = oMc.getThetaUVector();
  return {t[0], t[1], t[2], tu[0], tu[1], tu[2]};
}

void checkSimulatable(const Task &task) {
  if (!task.cMo) throw ConfigError(task.source, "pose.initial", "missing key (simulate starts the camera there)");
  for (size_t k = 0; k < task.scene.size(); ++k) {
    const auto &p = task.scene[k];
    if (!std::holds_alternative<CylinderPrimitive>(p) && !std::holds_alternative<SpherePrimitive>(p) &&
        !std::holds_alternative<SquarePrimitive>(p))
      throw ConfigError(task.source, "scene[" + std::to_string(k) + "].type",
                        primitiveTypeName(p) + " cannot be rendered and tracked in simulate (use cylinder, sphere or square)");
  }
}

}  // namespace

int runSimulate(const SimulateOptions &options) {
  Task task = loadTask(options.task_path);
  if (options.iterations) task.control.iterations = *options.iterations;
  checkSimulatable(task);

  ServoSession session(task);
  session.setMotionKnown(true);
  // The simulated world: the task's scene and camera unless render.scene /
  // render.camera perturb them; the controller keeps the task's model.
  const CameraSpec &render_camera = task.render.camera ? *task.render.camera : task.camera;
  const std::vector<Primitive> &world = task.render.scene.empty() ? task.scene : task.render.scene;
  std::optional<Renderer> renderer;
  if (!options.geometric)
    renderer.emplace(world, render_camera.cam, render_camera.width, render_camera.height, task.render.settings);
  FeatureStack truth = makeFeatureStack(world);
  setDesiredFeatures(task, truth);  // only as the reference the ground truth is aligned with
  // --geometric: the measurements come from the true geometry (its own copy: the ground truth below stays exact).
  FeatureStack sensed_world = makeFeatureStack(world);
  setDesiredFeatures(task, sensed_world);
  GeometricMeasurement geometric(sensed_world, task.render.settings.feature_noise, task.render.settings.seed);

  prepareOutputFolder(options.out_dir, options.force);
  RunLog log(options.out_dir, session.s_d().size(), true);
  copyTaskFile(options.task_path, options.out_dir);
  FrameWriter frames(options.out_dir, options.save_frames, options.video, 1.0 / task.control.dt);

  SimulatedCamera robot(task.control.dt);
  robot.setPosition(task.cMo->inverse());  // the object frame is the world frame
  // LoopSafety keeps every command within these: the camera never has to saturate again.
  robot.setMaxTranslationVelocity(task.control.max_velocity.translation);
  robot.setMaxRotationVelocity(task.control.max_velocity.rotation);
  LoopSafety safety(task.control.max_velocity);

  StageTimes render_times, track_times, control_times, log_times;
  RunOutcome outcome;
  Progress progress("simulate", task.control.iterations, options.quiet);
  auto summary = [&](const std::string &failure) {
    nlohmann::json j = commonSummary(task, session, outcome, "simulate", options.task_path, failure);
    j["timing_us"] = {{"render", render_times.summary()}, {"track", track_times.summary()},
                      {"control", control_times.summary()}, {"log", log_times.summary()}};
    j["geometric"] = options.geometric;
    writeSummary(options.out_dir, j);
  };

  try {
    vpImage<unsigned char> I;
    for (int k = 0; k < task.control.iterations; ++k) {
      vpHomogeneousMatrix cMo = robot.position().inverse();  // cMw: the world is the object's frame at k = 0
      if (task.target && k >= task.target->from) cMo = cMo * task.target->wMo((k - task.target->from) * task.control.dt);
      auto start = Clock::now();
      if (!options.geometric) {
        renderer->render(cMo, I);
        render_times.add(microsecondsSince(start));
      }

      LogRow row;
      row.iteration = k;
      row.t = k * task.control.dt;
      row.oMc = poseVector(cMo.inverse());
      vpColVector v(6, 0.0);
      start = Clock::now();
      try {
        if (options.geometric) {
          session.measure(geometric.measure(cMo));
        } else if (k == 0) {
          std::vector<TrackerSeed> seeds;
          for (const auto &primitive : world)
            seeds.push_back(seedFromGeometry(primitive, cMo, render_camera.cam, render_camera.width, render_camera.height));
          session.initTrackers(I, seeds);
        } else {
          session.track(I);
        }
        track_times.add(microsecondsSince(start));
      } catch (const TrackingLost &lost) {
        // Zero velocity, the row marked untracked, and stop (exit 3).
        outcome.lost(k, lost.what());
        outcome.untracked(k);
        row.tracked = false;
        row.s = session.s();
        row.s_d = session.s_d();
        row.err_norm = NAN;
        row.ground_truth = truth.fromGeometry(cMo);
        log.write(row);
        robot.setVelocity(v);
        safety.mustStop(outcome, k);  // a signal meanwhile is reported too
        break;
      }

      start = Clock::now();
      v = session.control(k);
      control_times.add(microsecondsSince(start));
      const SafeCommand command = safety.command(k, v, row);  // finite, within control.max_velocity

      row.err_norm = session.errorNorm();
      row.s = session.s();
      row.s_d = session.s_d();
      start = Clock::now();
      row.ground_truth = truth.fromGeometry(cMo);
      log.write(row);
      log_times.add(microsecondsSince(start));
      outcome.tracked(k, row.err_norm, task.control.convergence_threshold);
      if (frames.wants(k) && !options.geometric) {
        vpImage<vpRGBa> annotated;
        vpImageConvert::convert(I, annotated);
        session.draw(annotated);
        frames.write(k, annotated);
      }
      progress.update(k, row.err_norm, session.phase(k));

      const vpColVector applied = command.appliedVector();
      robot.setVelocity(applied);
      session.applied(k, applied);
      outcome.record(k, row.s, row.s_d, applied, &cMo);
      if (safety.mustStop(command, outcome, k)) break;
    }
  } catch (const std::exception &error) {
    progress.finish();
    summary(std::string("stopped by an error: ") + error.what());
    throw;
  }
  progress.finish();
  summary("");
  return finishRun(outcome, options.out_dir, options.quiet);
}

}  // namespace primservo
