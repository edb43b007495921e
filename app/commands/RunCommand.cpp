// `primservo run`: the trackers and the control law on a recorded sequence,
// open loop. Each frame is read, tracked (or, after a loss, re-detected
// once), and the camera velocity T_c the control law would send a robot is
// logged; nothing moves.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>

#include "AutoDetect.h"
#include "Cli.h"
#include "Commands.h"
#include "FrameWriter.h"
#include "ImageGeometry.h"
#include "ImageSource.h"
#include "LoopSafety.h"
#include "OutputFolder.h"
#include "Overlay.h"
#include "Progress.h"
#include "RunLog.h"
#include "RunOutcome.h"
#include "ServoSession.h"
#include "Task.h"

namespace primservo {
namespace {

std::string sceneKey(size_t k) { return "scene[" + std::to_string(k) + "]"; }

const std::optional<ImageInit> &initOf(const Primitive &p) {
  static const std::optional<ImageInit> none;
  if (const auto *c = std::get_if<CylinderPrimitive>(&p)) return c->init;
  if (const auto *s = std::get_if<SpherePrimitive>(&p)) return s->init;
  if (const auto *l = std::get_if<LinePrimitive>(&p)) return l->init;
  if (const auto *e = std::get_if<EllipsePrimitive>(&p)) return e->init;
  if (const auto *q = std::get_if<SquarePrimitive>(&p)) return q->init;
  return none;
}

void checkRunnable(const Task &task) {
  for (size_t k = 0; k < task.scene.size(); ++k) {
    const auto &p = task.scene[k];
    if (std::holds_alternative<PointPrimitive>(p))
      throw ConfigError(task.source, sceneKey(k) + ".type",
                        "point cannot be tracked in run (use cylinder, sphere, square, line or ellipse)");
  }
}

vpImagePoint pixel(const PixelPoint &p) {
  vpImagePoint ip;
  ip.set_uv(p[0], p[1]);
  return ip;
}

/// The seed given by the task's init points, checked against the image size.
TrackerSeed seedFromPoints(const Task &task, size_t k, const ImageInit &init, unsigned width, unsigned height) {
  for (size_t i = 0; i < init.points.size(); ++i) {
    const auto &p = init.points[i];
    if (!(p[0] >= 0 && p[1] >= 0 && p[0] <= width - 1.0 && p[1] <= height - 1.0)) {
      std::ostringstream text;
      text << "point " << i << " (" << p[0] << ", " << p[1] << ") is outside the " << width << "x" << height
           << " image";
      throw ConfigError(task.source, sceneKey(k) + ".init", text.str());
    }
  }
  TrackerSeed seed;
  const Primitive &p = task.scene[k];
  if (std::holds_alternative<CylinderPrimitive>(p)) {
    seed.lines.push_back({pixel(init.points[0]), pixel(init.points[1])});
    seed.lines.push_back({pixel(init.points[2]), pixel(init.points[3])});
  } else if (std::holds_alternative<LinePrimitive>(p)) {
    seed.lines.push_back({pixel(init.points[0]), pixel(init.points[1])});
  } else if (std::holds_alternative<SquarePrimitive>(p)) {
    seed = seedFromCorners({pixel(init.points[0]), pixel(init.points[1]), pixel(init.points[2]), pixel(init.points[3])});
  } else {
    for (const auto &q : init.points) seed.ellipse_points.push_back(pixel(q));
  }
  return seed;
}

nlohmann::json pointsRecord(const Primitive &p, const ImageInit &init) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto &q : init.points) points.push_back({q[0], q[1]});
  return {{"type", primitiveTypeName(p)}, {"mode", "points"}, {"points", points}};
}

void drawSeed(vpImage<vpRGBa> &I, const TrackerSeed &seed) {
  for (const auto &line : seed.lines) vpImageDraw::drawLine(I, line[0], line[1], vpColor::yellow, 2);
  for (const auto &p : seed.ellipse_points) vpImageDraw::drawCross(I, p, 7, vpColor::yellow, 2);
  if (seed.has_ellipse && seed.ellipse_points.empty())
    drawEllipse(I, seed.ellipse_center, seed.n20, seed.n11, seed.n02, vpColor::yellow, 2);
}

/// One event of the run, with both numberings: the file's (frame) and the log row's (iteration).
nlohmann::json event(long frame, int iteration) { return {{"frame", frame}, {"iteration", iteration}}; }

/// What points detection at the primitive: the task's near points and region
/// at the start; after a loss the motion filter's prediction and its gate.
DetectionHint hintFor(const Task &task, size_t p, const ServoSession &session, bool after_loss) {
  DetectionHint hint;
  hint.cam = task.camera.pinhole();
  if (const auto &init = initOf(task.scene[p])) {
    for (const auto &q : init->near) hint.near.push_back(pixel(q));
    hint.roi = init->roi;
  }
  if (after_loss) {
    hint.predicted = session.predicted(p);
    // The gate widens with the prediction's uncertainty, which grows every frame
    // without a measurement, up to twice its width.
    hint.gate_px = task.tracker.redetect_gate_px + std::min(3 * session.predictionSigmaPx(p), task.tracker.redetect_gate_px);
  }
  return hint;
}

}  // namespace

int runRecorded(const RunOptions &options) {
  const Task task = loadTask(options.task_path);
  checkRunnable(task);
  ImageSource source({options.images, options.first, options.last, options.step, options.skip_missing,
                      task.camera.width, task.camera.height, task.source});
  ServoSession session(task);
  session.setMotionKnown(false);  // open loop: jumps are measured against the previous frame

  prepareOutputFolder(options.out_dir, options.force);
  RunLog log(options.out_dir, session.s_d().size(), false);
  copyTaskFile(options.task_path, options.out_dir);
  FrameWriter frames(options.out_dir, options.save_frames, options.video, 1.0 / task.control.dt);

  StageTimes read_times, track_times, control_times;
  RunOutcome outcome;
  int frames_read = 0;
  std::optional<Undistortion> undistortion;
  if (task.camera.distorted) undistortion.emplace(task.camera.cam, task.camera.width, task.camera.height);
  nlohmann::json detected = nlohmann::json::array(), losses = nlohmann::json::array();
  nlohmann::json reinitialised = nlohmann::json::array();
  Progress progress("run", source.count(), options.quiet);
  LoopSafety safety(task.control.max_velocity);

  auto summary = [&](const std::string &failure) {
    nlohmann::json j = commonSummary(task, session, outcome, "run", options.task_path, failure);
    j["images"] = options.images;
    j["frames"] = {{"first", source.first()}, {"last", source.last()}, {"step", options.step}, {"read", frames_read}};
    j["losses"] = losses;
    j["reinitialised_frames"] = reinitialised;
    nlohmann::json missing = nlohmann::json::array();
    for (long f : source.skipped()) missing.push_back({{"frame", f}, {"iteration", nullptr}});
    j["missing_frames"] = missing;
    j["tracker_restarts"] = session.trackerRestarts();
    j["detected"] = detected;
    j["timing_us"] = {{"read", read_times.summary()}, {"track", track_times.summary()},
                      {"control", control_times.summary()}};
    writeSummary(options.out_dir, j);
  };

  bool initialised = false;  // the trackers have started once (else this frame starts them)
  int lost_frames = 0;       // frames since the loss, without re-detection (0: tracking)
  try {
    vpImage<unsigned char> I;
    while (true) {
      auto start = Clock::now();
      if (!source.next(I)) break;
      read_times.add(microsecondsSince(start));
      ++frames_read;
      if (I.getWidth() != task.camera.width || I.getHeight() != task.camera.height)
        throw ConfigError(source.frameName(), "",
                          "the image is " + std::to_string(I.getWidth()) + "x" + std::to_string(I.getHeight()) +
                              " but the camera of " + task.source + " is " + std::to_string(task.camera.width) + "x" +
                              std::to_string(task.camera.height));
      if (undistortion) undistortion->apply(I);  // the trackers work in the pinhole model
      const int k = source.position();
      const long frame = source.frameIndex();

      LogRow row;
      row.iteration = k;
      row.t = k * task.control.dt;
      vpColVector v(6, 0.0);
      std::vector<TrackerSeed> seeds;  // of this frame's detection or initialisation, for drawing
      const auto predictions = predictionsOf(session);  // where this frame's primitives are expected
      const bool redetect = initialised && lost_frames > 0;
      start = Clock::now();
      try {
        if (!initialised || redetect) {
          Detector detector(I);
          for (size_t p = 0; p < task.scene.size(); ++p) {
            const auto &init = initOf(task.scene[p]);
            nlohmann::json record;
            std::string description;
            if (!initialised && init && !init->automatic()) {
              seeds.push_back(seedFromPoints(task, p, *init, I.getWidth(), I.getHeight()));
              record = pointsRecord(task.scene[p], *init);
              description = "from the task's init points";
            } else {
              try {
                seeds.push_back(detector.detect(task.scene[p], description, record, hintFor(task, p, session, redetect)));
              } catch (const DetectionFailed &e) {
                throw TrackingLost(sceneKey(p) + " " + primitiveTypeName(task.scene[p]) +
                                   (redetect ? ": re-detection failed: " : ": automatic detection failed: ") + e.what());
              }
            }
            record["primitive"] = p;
            record["iteration"] = k;
            record["frame"] = frame;
            detected.push_back(record);
            if (!options.quiet)
              std::cerr << "primservo: frame " << frame << " (iteration " << k << "): " << sceneKey(p) << " "
                        << primitiveTypeName(task.scene[p]) << (redetect ? " re-detected: " : " initialised: ")
                        << description << "\n";
          }
          if (!initialised) {
            session.initTrackers(I, seeds);
          } else {
            for (size_t p = 0; p < seeds.size(); ++p) session.reinitTracker(p, I, seeds[p]);
            session.updateFeatures();
            reinitialised.push_back(event(frame, k));
          }
          initialised = true;
          lost_frames = 0;
        } else {
          session.track(I);
        }
        track_times.add(microsecondsSince(start));
      } catch (const TrackingLost &lost) {
        // Zero velocity and the row marked untracked; the next frames try to
        // re-detect the primitive where its motion says it is, within the
        // budget, then stop (exit 3).
        const bool first_loss = lost_frames == 0;
        nlohmann::json loss = event(frame, k);
        loss["reason"] = lost.what();
        if (first_loss || !initialised) losses.push_back(loss);
        row.tracked = false;
        row.s = session.s();
        row.s_d = session.s_d();
        row.err_norm = NAN;
        log.write(row);
        outcome.untracked(k);
        session.applied(k, v);
        session.coast();
        if (frames.wants(k, true)) {
          vpImage<vpRGBa> annotated;
          vpImageConvert::convert(I, annotated);
          for (const auto &seed : seeds) drawSeed(annotated, seed);
          drawOverlay(annotated, session, task.camera.pinhole(), predictions,
                      {frame, k, NAN, false, std::string("lost: ") + lost.what()}, false);
          frames.write(k, annotated, first_loss, frame);
        }
        if (safety.mustStop(outcome, k)) break;
        ++lost_frames;
        if (!initialised && !options.quiet)
          std::cerr << "primservo: frame " << frame << " (iteration " << k << "): " << lost.what()
                    << "; detecting again in the next frame\n";
        if (lost_frames > task.tracker.redetect_frames) {  // the first initialisation too has this budget
          outcome.lost(k, losses.back().value("reason", std::string()) + " (not re-detected within " +
                              std::to_string(task.tracker.redetect_frames) + " frames)");
          break;
        }
        if (first_loss && initialised && !options.quiet)
          std::cerr << "primservo: frame " << frame << " (iteration " << k << "): tracking lost (" << lost.what()
                    << "); re-detecting near the prediction for up to " << task.tracker.redetect_frames << " frames\n";
        continue;
      }

      start = Clock::now();
      v = session.control(k);
      control_times.add(microsecondsSince(start));
      const SafeCommand command = safety.command(k, v, row);  // finite, within control.max_velocity
      session.applied(k, command.appliedVector());

      row.err_norm = session.errorNorm();
      row.s = session.s();
      row.s_d = session.s_d();
      log.write(row);
      outcome.tracked(k, row.err_norm, task.control.convergence_threshold);
      outcome.record(k, row.s, row.s_d, v);
      const bool detection_frame = !seeds.empty();
      if (frames.wants(k, detection_frame)) {
        vpImage<vpRGBa> annotated;
        vpImageConvert::convert(I, annotated);
        for (const auto &seed : seeds) drawSeed(annotated, seed);
        drawOverlay(annotated, session, task.camera.pinhole(), predictions,
                    {frame, k, row.err_norm, true, detection_frame ? (reinitialised.empty() || reinitialised.back()["iteration"] != k ? "initialised" : "re-detected") : ""});
        frames.write(k, annotated, detection_frame, frame);
      }
      progress.update(k, row.err_norm, session.phase(k));
      if (safety.mustStop(command, outcome, k)) break;
    }
    if (lost_frames > 0 && !outcome.stoppedEarly()) {  // the sequence ended before tracking came back
      const std::string reason = losses.empty() ? std::string("no frame") : losses.back().value("reason", std::string());
      outcome.lost(outcome.iterations_done - 1, reason + " (the sequence ended before re-detection)");
    }
    if (!initialised && !outcome.stoppedEarly()) outcome.lost(outcome.iterations_done - 1, "never initialised");
  } catch (const std::exception &error) {
    progress.finish();
    summary(std::string("stopped by an error: ") + error.what());
    throw;
  }
  progress.finish();
  summary("");
  return finishRun(outcome, options.out_dir, options.quiet, " and not recovered");
}

}  // namespace primservo
