#include "RecordedFrames.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>

#include "AutoDetect.h"
#include "ImageGeometry.h"
#include "PrimitiveKind.h"

namespace primservo {
namespace {

std::string sceneKey(size_t k) { return "scene[" + std::to_string(k) + "]"; }

/// How the task says the primitive's tracker starts (init points, auto), if it says.
const std::optional<ImageInit> &initOf(const Primitive &p) {
  static const std::optional<ImageInit> none;
  const std::optional<ImageInit> *init = kindOf(p).init(p);
  return init ? *init : none;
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
  std::vector<vpImagePoint> pixels;
  for (const auto &p : init.points) pixels.push_back(pixel(p));
  return kindOf(task.scene[k]).seedFromPoints(pixels);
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

/// Where a lost primitive is looked for: where its motion goes on, or where it
/// was last seen (a hand-held camera stops and turns back: the constant-velocity
/// prediction then runs away from the object, more every frame).
enum class LostReference { predicted, last_seen };

// The image speed a lost primitive is allowed since it was last seen (the
// issue's hand-held camera: up to 25 px a frame), and how fast a lost line
// may turn in the image (an edge of a box the camera orbits turns 1-2° a
// frame on ViSP-images/mbt/cube).
constexpr double kLostImageSpeedPx = 25, kLostImageTurnDeg = 3;
// A lost ellipse with no look: its gate grows kLostSpeedFactor times the image
// speed it had, plus kLostSpeedFloorPx, a frame (at most kLostImageSpeedPx).
constexpr double kLostSpeedFactor = 1.5, kLostSpeedFloorPx = 3;

/// The image speed (pixels a frame) of a lost ellipse's centre before the
/// loss: its prediction's distance from where it was last tracked, over the
/// frames the prediction went on.
double lostEllipseSpeedPx(const ServoSession &session, size_t p, int lost_frames, double px) {
  const auto predicted = session.predicted(p);
  const auto &last = session.lastTracked(p);
  if (!predicted || !predicted->ellipse || !last.ellipse) return kLostImageSpeedPx;
  return std::hypot(predicted->ellipse->xc - last.ellipse->xc, predicted->ellipse->yc - last.ellipse->yc) *
         px / (lost_frames + 1);
}
// How far (degrees) an edge detected near the task's init points may turn
// from the line they draw: clicks a few pixels off at both ends of a short
// line turn it by up to ~10°; another edge near them crosses it.
constexpr double kClickedLineTurnDeg = 20;
// A line detected near a line's init points passes within the first search's
// reach (tracker.range) and this much more of one of them, at least.
constexpr double kClickReachSlackPx = 3;

/// The lines a line's or cylinder's init points draw (pairs of points, in
/// order), normalised; nothing for pairs of one point.
std::optional<ImageMeasurement> clickedLines(const vpCameraParameters &cam, const std::vector<PixelPoint> &points) {
  if (points.size() < 2 || points.size() % 2 != 0) return std::nullopt;
  ImageMeasurement drawn;
  for (size_t i = 0; i + 1 < points.size(); i += 2) {
    const double x1 = (points[i][0] - cam.get_u0()) / cam.get_px(), y1 = (points[i][1] - cam.get_v0()) / cam.get_py();
    const double x2 = (points[i + 1][0] - cam.get_u0()) / cam.get_px(), y2 = (points[i + 1][1] - cam.get_v0()) / cam.get_py();
    const double length = std::hypot(x2 - x1, y2 - y1);
    if (!(length > 0)) return std::nullopt;
    ImageLine l;
    l.theta = std::atan2(x2 - x1, -(y2 - y1));  // the normal (-(y2 - y1), x2 - x1)
    l.rho = x1 * std::cos(l.theta) + y1 * std::sin(l.theta);
    drawn.lines.push_back(l);
  }
  return drawn;
}

/// What points detection at the primitive: the task's near points and region
/// at the start; after a loss the reference and the gate around it.
DetectionHint hintFor(const Task &task, size_t p, const ServoSession &session, const vpImage<unsigned char> &I,
                      int lost_frames, LostReference reference = LostReference::predicted) {
  const bool after_loss = lost_frames > 0;
  DetectionHint hint;
  hint.cam = task.camera.pinhole();
  if (const auto &init = initOf(task.scene[p])) {
    // The near pixels point at the object in the first frame; after a loss
    // the primitive is looked for where it was going or was last seen (the
    // camera has moved since: those pixels may now lie on another edge).
    if (!after_loss) {
      for (const auto &q : init->near) hint.near.push_back(pixel(q));
      // Init points that did not start the tracker (a few pixels off a faint
      // edge, past the first search's reach) point at the object as near
      // pixels do (RecordedFrames::initialise): an ellipse's lie on its
      // contour; a line's or a cylinder's centroid lies on the line or
      // between the limbs (their ends may lie beyond the edge found).
      if (!init->points.empty()) {
        const std::string type = primitiveTypeName(task.scene[p]);
        if (type == "line" || type == "cylinder") {
          double u = 0, v = 0;
          for (const auto &q : init->points) u += q[0], v += q[1];
          const double n = static_cast<double>(init->points.size());
          hint.near.push_back(pixel({u / n, v / n}));
          // The points also draw the line (a cylinder's two limbs): an edge
          // across it is not what they point at (a sheet's edge at 0.4 times
          // its contrast, ~4 grey levels, was taken on another edge 81° off,
          // 17 px from the points' middle).
          hint.last_seen = clickedLines(task.camera.pinhole(), init->points);
          hint.gate_deg = kClickedLineTurnDeg;
          // And it passes near one of them at least (a line's points; not a
          // cylinder's, whose limbs are judged by the angle alone): on
          // defocused frames of mbt/cube the sheet's faint edge was not
          // found, but the cube's base edge 19-24 px from both points was.
          if (type == "line") {
            for (const auto &q : init->points) hint.clicked.push_back(pixel(q));
            hint.clicked_reach_px = task.tracker.range + kClickReachSlackPx;
          }
        } else {
          for (const auto &q : init->points) hint.near.push_back(pixel(q));
        }
      }
      // As close as a re-detection's gate (the README's promise): a pixel 37 px
      // from mire-2's square took the box's bottom edge where the square's
      // side it pointed at had no contrast.
      hint.gate_px = task.tracker.redetect_gate_px;
    }
    hint.roi = init->roi;
  }
  if (after_loss) {
    // A line's angle has its own gate, from where it was last seen, which
    // does not grow with the distance gate nor follow the prediction's rate:
    // a line turned by more than it may have turned since the loss is another
    // edge (on mbt/cube another side of the same box, 72° off; on
    // mbt-depth/castel a crenellated roof line's noisy rate turned the
    // prediction 11° in a frame, and a box's edge 18° off was taken).
    hint.last_seen = session.lastTracked(p);
    hint.gate_deg = task.tracker.max_jump_deg + kLostImageTurnDeg * lost_frames;
    // What was tracked before the loss judges the candidates by their looks:
    // the nearest edge where a line left the view may be a bar beside it.
    hint.accept = [&session, &I, p](const TrackerSeed &candidate) {
      const auto resembles = session.resembles(p, I, candidate);
      return !resembles || *resembles;
    };
    // A judge that refuses what it cannot judge (the lenient one above lets it through).
    const auto looks_like_it = [&session, &I, p](const TrackerSeed &candidate) {
      const auto resembles = session.resembles(p, I, candidate);
      return resembles && *resembles;
    };
    if (reference == LostReference::predicted) {
      // No prediction yet (a loss on the frame after a re-detection): where it was last seen.
      hint.predicted = session.predicted(p);
      if (!hint.predicted) hint.predicted = session.lastTracked(p);
      // The gate widens with the prediction's uncertainty, which grows every frame
      // without a measurement, up to twice its width.
      hint.gate_px = task.tracker.redetect_gate_px + std::min(3 * session.predictionSigmaPx(p), task.tracker.redetect_gate_px);
      // Faint edges only where the motion goes on, within the re-detection
      // gate, and judged by the look (not where it was last seen, within a
      // gate grown for a camera that turned back: a hand-held line gone out
      // of view was taken there on a faint texture edge by the border).
      if (session.knowsAppearance(p)) {
        hint.accept_faint = looks_like_it;
        hint.faint_gate_px = task.tracker.redetect_gate_px;
      }
    } else {
      // Back where it was last seen: as close as the gate's floor (a parallel
      // edge 40-80 px away is another object, not the one that left the view).
      hint.predicted = session.lastTracked(p);
      hint.gate_px = task.tracker.max_jump_px;
      if (!session.knowsAppearance(p) && hint.predicted->ellipse) {
        // An ellipse has no learnt look, but its size: the gate grows as
        // below, further (a hand-held sphere lost as the camera turned was
        // 40-75 px from where it was last seen 1-3 frames later), and only
        // one ellipse alike inside it is taken.
        // It grows with the speed the ellipse had before the loss: mire-2's
        // dot, nearly still but lost for 7 frames under a 9 px motion blur,
        // was taken on another dot 66 px away (the only one the blurred frame
        // let the detector find).
        const double growth = std::clamp(kLostSpeedFactor * lostEllipseSpeedPx(session, p, lost_frames, hint.cam.get_px()) + kLostSpeedFloorPx,
                                         kLostSpeedFloorPx, kLostImageSpeedPx);
        hint.gate_px = std::min(task.tracker.max_jump_px + growth * lost_frames, 4 * task.tracker.redetect_gate_px);
        hint.unique = true;
      }
      if (session.knowsAppearance(p)) {
        // A tracker that knows the primitive's look judges every candidate, and
        // the primitive may have moved on since it was lost (the camera turned
        // back, or went on while the prediction ran the other way): the gate
        // grows kLostImageSpeedPx a lost frame, up to four times the
        // re-detection gate (a hand-held cylinder was 60-100 px from where it
        // was last seen 3-5 frames later), and a candidate it cannot judge is
        // refused.
        hint.gate_px = std::min(task.tracker.max_jump_px + kLostImageSpeedPx * lost_frames, 4 * task.tracker.redetect_gate_px);
        hint.accept = looks_like_it;
      }
    }
  }
  return hint;
}

/// Whether the primitive's detection takes the candidate nearest given
/// pixels (lines, cylinders, ellipses, spheres; not squares or dots).
bool detectsNearPixels(const Primitive &p) {
  const std::string type = primitiveTypeName(p);
  return type == "line" || type == "cylinder" || type == "ellipse" || type == "sphere";
}

std::string frameAt(long frame, int iteration) {
  return "frame " + std::to_string(frame) + " (iteration " + std::to_string(iteration) + "): ";
}

}  // namespace

RecordedFrames::RecordedFrames(const Task &task, ServoSession &session, ImageSource &images, const RunOptions &options,
                               FrameWriter &frames, RunMessages &messages)
    : task_(task), session_(session), images_(images), options_(options), frames_(frames), messages_(messages) {
  if (task.camera.distorted) undistortion_.emplace(task.camera.cam, task.camera.width, task.camera.height);
}

bool RecordedFrames::next(vpImage<unsigned char> &I, LogRow &row) {
  const auto start = Clock::now();
  if (!images_.next(I)) return false;
  read_times_.add(microsecondsSince(start));
  ++frames_read_;
  if (I.getWidth() != task_.camera.width || I.getHeight() != task_.camera.height)
    throw ConfigError(images_.frameName(), "",
                      "the image is " + std::to_string(I.getWidth()) + "x" + std::to_string(I.getHeight()) +
                          " but the camera of " + task_.source + " is " + std::to_string(task_.camera.width) + "x" +
                          std::to_string(task_.camera.height));
  if (undistortion_) undistortion_->apply(I);  // the trackers work in the pinhole model
  const int k = images_.position();
  frame_ = images_.frameIndex();
  row.iteration = k;
  row.t = k * task_.control.dt;
  seeds_.clear();
  predictions_ = predictionsOf(session_);  // where this frame's primitives are expected
  return true;
}

void RecordedFrames::measure(const vpImage<unsigned char> &I, const LogRow &row) {
  const bool redetect = initialised_ && lost_frames_ > 0;
  if (!initialised_ || redetect) {
    initialise(I, row.iteration, redetect);
    return;
  }
  try {
    session_.track(I);
    ++tracked_since_start_;
  } catch (const TrackingLost &lost) {
    if (tracked_since_start_ > 0 || !redetectInSameFrame(I, row.iteration, lost)) throw;
  }
}

bool RecordedFrames::redetectInSameFrame(const vpImage<unsigned char> &I, int k, const TrackingLost &lost) {
  // Lost in the first frame after a (re)start, the primitive is looked for
  // again in that frame, near its prediction, as in the frames after a loss:
  // the first search after a start knows nothing of the motion, and a dot of
  // ViSP-images/mire-2 that moved 24 px in three frames was within it, but so
  // were the edges of its square, and the gate refused the fit through both;
  // detection found it. Later losses wait for the next frame: re-detected in
  // their own frame, the hand-held line variants had 14 rows on another
  // object. The loss stays on record (check's "tracking kept" fails).
  messages_.note(frameAt(frame_, k) + "tracking lost (" + lost.what() + "); re-detecting in this frame");
  const size_t detected_before = detected_.size();
  lost_frames_ = 1;  // one frame since it was last seen
  try {
    initialise(I, k, /*redetect=*/true);
  } catch (const TrackingLost &failed) {
    messages_.note(frameAt(frame_, k) + failed.what());
    lost_frames_ = 0;
    seeds_.clear();
    detected_.erase(detected_.begin() + static_cast<std::ptrdiff_t>(detected_before), detected_.end());
    return false;
  }
  nlohmann::json loss = event(frame_, k);
  loss["reason"] = lost.what();
  loss["redetected_in_frame"] = true;
  losses_.push_back(loss);
  return true;
}

void RecordedFrames::initialise(const vpImage<unsigned char> &I, int k, bool redetect) {
  Detector detector(I);
  for (size_t p = 0; p < task_.scene.size(); ++p) {
    const auto &init = initOf(task_.scene[p]);
    nlohmann::json record;
    std::string description;
    // The task's init points start the trackers on the first frame; when they
    // did not (a user's points 20-30 px off a faint edge: ViSP's first search
    // found no site), the next frames detect the primitive near them, and
    // start from the points again when nothing is found there (the first
    // frame may have been the trouble: blur). Squares and dots, whose
    // detection does not look near given pixels, start from the points again.
    const bool from_points = !initialised_ && init && !init->automatic();
    const bool near_points = from_points && lost_frames_ > 0 && detectsNearPixels(task_.scene[p]);
    if (from_points && !near_points) {
      seeds_.push_back(seedFromPoints(task_, p, *init, I.getWidth(), I.getHeight()));
      record = pointsRecord(task_.scene[p], *init);
      description = "from the task's init points";
    } else if (near_points) {
      try {
        seeds_.push_back(detector.detect(task_.scene[p], description, record, hintFor(task_, p, session_, I, 0)));
        record["near"] = "init_points";
        description += " (near the task's init points, which did not start it)";
      } catch (const DetectionFailed &e) {
        seeds_.push_back(seedFromPoints(task_, p, *init, I.getWidth(), I.getHeight()));
        record = pointsRecord(task_.scene[p], *init);
        description = std::string("from the task's init points again (nothing detected near them: ") + e.what() + ")";
      }
    } else {
      try {
        try {
          seeds_.push_back(detector.detect(task_.scene[p], description, record, hintFor(task_, p, session_, I, redetect ? lost_frames_ : 0)));
        } catch (const DetectionFailed &) {
          if (!redetect) throw;
          seeds_.push_back(detector.detect(task_.scene[p], description, record,
                                           hintFor(task_, p, session_, I, lost_frames_, LostReference::last_seen)));
          record["near"] = "last_seen";
        }
      } catch (const DetectionFailed &e) {
        throw TrackingLost(sceneKey(p) + " " + primitiveTypeName(task_.scene[p]) +
                           (redetect ? ": re-detection failed: " : ": automatic detection failed: ") + e.what());
      }
    }
    record["primitive"] = p;
    record["iteration"] = k;
    record["frame"] = frame_;
    detected_.push_back(record);
    messages_.note(frameAt(frame_, k) + sceneKey(p) + " " + primitiveTypeName(task_.scene[p]) +
                   (redetect ? " re-detected: " : " initialised: ") + description);
  }
  if (!initialised_) {
    session_.initTrackers(I, seeds_);
  } else {
    for (size_t p = 0; p < seeds_.size(); ++p) session_.reinitTracker(p, I, seeds_[p]);
    session_.updateFeatures();
    reinitialised_.push_back(event(frame_, k));
  }
  initialised_ = true;
  lost_frames_ = 0;
  tracked_since_start_ = 0;
}

void RecordedFrames::annotate(const vpImage<unsigned char> &I, vpImage<vpRGBa> &annotated, const OverlayStatus &status,
                              bool tracked_primitives) const {
  vpImageConvert::convert(I, annotated);
  for (const auto &seed : seeds_) drawSeed(annotated, seed);
  drawOverlay(annotated, session_, task_.camera.pinhole(), predictions_, status, tracked_primitives);
}

void RecordedFrames::lost(const TrackingLost &lost, const vpImage<unsigned char> &I, const LogRow &row, RunOutcome &) {
  // The next frames try to re-detect the primitive where its motion says it
  // is, within the budget, then stop (exit 3).
  const int k = row.iteration;
  first_loss_ = lost_frames_ == 0;
  nlohmann::json loss = event(frame_, k);
  loss["reason"] = lost.what();
  if (first_loss_ || !initialised_) losses_.push_back(loss);
  session_.applied(k, vpColVector(6, 0.0));
  session_.coast();
  if (frames_.wants(k, true)) {
    vpImage<vpRGBa> annotated;
    annotate(I, annotated, {frame_, k, NAN, false, std::string("lost: ") + lost.what()}, false);
    frames_.write(k, annotated, first_loss_, frame_);
  }
}

bool RecordedFrames::retry(const TrackingLost &lost, const LogRow &row, RunOutcome &outcome) {
  const int k = row.iteration;
  ++lost_frames_;
  if (!initialised_) messages_.note(frameAt(frame_, k) + lost.what() + "; detecting again in the next frame");
  if (!first_loss_ && initialised_) {
    // Why each re-detection failed, for the person who must tune the task.
    nlohmann::json attempt = event(frame_, k);
    attempt["reason"] = lost.what();
    losses_.back()["redetection_failures"].push_back(attempt);
    messages_.note(frameAt(frame_, k) + lost.what());
  }
  if (lost_frames_ > task_.tracker.redetect_frames) {  // the first initialisation too has this budget
    outcome.lost(k, losses_.back().value("reason", std::string()) + " (not re-detected within " +
                        std::to_string(task_.tracker.redetect_frames) + " frames)");
    return false;
  }
  if (first_loss_ && initialised_)
    messages_.note(frameAt(frame_, k) + "tracking lost (" + lost.what() + "); re-detecting near the prediction for up to " +
                   std::to_string(task_.tracker.redetect_frames) + " frames");
  return true;
}

void RecordedFrames::saveFrame(const vpImage<unsigned char> &I, const LogRow &row) {
  const int k = row.iteration;
  const bool detection_frame = !seeds_.empty();
  if (!frames_.wants(k, detection_frame)) return;
  const bool redetected = !reinitialised_.empty() && reinitialised_.back()["iteration"] == k;
  vpImage<vpRGBa> annotated;
  annotate(I, annotated, {frame_, k, row.err_norm, true, detection_frame ? (redetected ? "re-detected" : "initialised") : ""},
           true);
  frames_.write(k, annotated, detection_frame, frame_);
}

void RecordedFrames::end(RunOutcome &outcome) {
  if (lost_frames_ > 0 && !outcome.stoppedEarly()) {  // the sequence ended before tracking came back
    const std::string reason = losses_.empty() ? std::string("no frame") : losses_.back().value("reason", std::string());
    outcome.lost(outcome.iterations_done - 1, reason + " (the sequence ended before re-detection)");
  }
  if (!initialised_ && !outcome.stoppedEarly()) outcome.lost(outcome.iterations_done - 1, "never initialised");
}

void RecordedFrames::summarise(nlohmann::json &j, const LoopTimes &times) const {
  j["images"] = options_.images;
  j["frames"] = {{"first", images_.first()}, {"last", images_.last()}, {"step", options_.step}, {"read", frames_read_}};
  j["losses"] = losses_;
  j["reinitialised_frames"] = reinitialised_;
  nlohmann::json missing = nlohmann::json::array();
  for (long f : images_.skipped()) missing.push_back({{"frame", f}, {"iteration", nullptr}});
  j["missing_frames"] = missing;
  j["tracker_restarts"] = session_.trackerRestarts();
  j["detected"] = detected_;
  j["timing_us"] = {{"read", read_times_.summary()}, {"track", times.track.summary()},
                    {"control", times.control.summary()}};
}

}  // namespace primservo
