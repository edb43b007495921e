// Tracking: primservo's trackers (app/Tracking.cpp: ViSP's moving edges plus
// sub-pixel refinement, restarts, loss checks) against bare vpMeLine /
// vpMeEllipse with the same vpMe settings, on the same harness-generated
// frames (primservo-harness generate), both started from the ground truth of
// frame 0. Time: median thread CPU time of one frame's track. Accuracy: the
// features of each, through the same feature block, against ground_truth.csv.
//
//   bench_tracking SEQUENCE_DIR   → one JSON object on stdout

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <visp3/core/vpMath.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/me/vpMeEllipse.h>
#include <visp3/me/vpMeLine.h>
#include <visp3/visual_features/vpFeatureBuilder.h>

#include "BenchClock.h"
#include "FeatureBlocks.h"
#include "Task.h"
#include "Tracking.h"

using namespace primservo;
using primservo::bench::cpuMicroseconds;
using primservo::bench::median;

namespace {

std::vector<std::map<std::string, double>> readGroundTruth(const std::string &path) {
  std::ifstream in(path);
  std::string line;
  auto strip = [](std::string &text) {  // the csv module ends rows with \r\n
    if (!text.empty() && text.back() == '\r') text.pop_back();
  };
  std::getline(in, line);
  strip(line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    strip(line);
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::map<std::string, double> row;
    for (const auto &name : names) {
      std::string value;
      std::getline(fields, value, ',');
      row[name] = std::stod(value);
    }
    rows.push_back(row);
  }
  return rows;
}

vpHomogeneousMatrix poseOf(const std::map<std::string, double> &row) {
  return vpHomogeneousMatrix(row.at("cMo_tx"), row.at("cMo_ty"), row.at("cMo_tz"), row.at("cMo_rx"), row.at("cMo_ry"),
                             row.at("cMo_rz"));
}

/// Bare ViSP on the same seed and the same vpMe settings as app/Tracking.cpp.
class BareVisp {
 public:
  BareVisp(const TrackerSpec &s, const vpCameraParameters &cam, bool ellipse) : cam_(cam) {
    me_.setRange(unsigned(s.range));
    me_.setThreshold(s.threshold);
    me_.setSampleStep(ellipse ? s.ellipse_sample_step : s.sample_step);
    me_.setMaskSize(unsigned(s.mask_size));
    me_.setMaskNumber(180);
  }
  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) {
    for (const auto &segment : seed.lines) {
      lines_.push_back(std::make_unique<vpMeLine>());
      lines_.back()->setMe(&me_);
      lines_.back()->setDisplay(vpMeSite::NONE);
      lines_.back()->computeRhoSignFromIntensity(false);
      lines_.back()->initTracking(I, segment[0], segment[1]);
    }
    if (seed.has_ellipse) {
      ellipse_ = std::make_unique<vpMeEllipse>();
      ellipse_->setMe(&me_);
      ellipse_->setDisplay(vpMeSite::NONE);
      vpColVector param(5);
      param[0] = seed.ellipse_center.get_u(), param[1] = seed.ellipse_center.get_v();
      param[2] = seed.n20, param[3] = seed.n11, param[4] = seed.n02;
      ellipse_->initTracking(I, param);
    }
  }
  void track(const vpImage<unsigned char> &I) {
    for (auto &line : lines_) line->track(I);
    if (ellipse_) ellipse_->track(I);
  }
  ImageMeasurement measurement() const {
    ImageMeasurement m;
    for (const auto &line : lines_) {
      vpFeatureLine feature;
      vpFeatureBuilder::create(feature, cam_, *line);
      m.lines.push_back({feature.getRho(), feature.getTheta()});
    }
    if (ellipse_) {
      const vpImagePoint c = ellipse_->getCenter();
      const vpColVector n = ellipse_->get_nij();
      const double px = cam_.get_px(), py = cam_.get_py();
      m.ellipse = ImageEllipse{(c.get_u() - cam_.get_u0()) / px, (c.get_v() - cam_.get_v0()) / py, n[0] / (px * px),
                               n[1] / (px * py), n[2] / (py * py)};
    }
    return m;
  }

 private:
  vpCameraParameters cam_;
  vpMe me_;
  std::vector<std::unique_ptr<vpMeLine>> lines_;
  std::unique_ptr<vpMeEllipse> ellipse_;
};

/// Per-frame errors of a feature vector against the ground truth: lines
/// (max over lines of |Δρ| in pixels and |Δθ| in degrees) or the sphere
/// (centre in pixels, μ relative).
struct Errors {
  std::vector<double> a, b;
  void add(const std::vector<std::string> &names, const std::vector<double> &s, const std::map<std::string, double> &gt,
           double px) {
    double ea = 0, eb = 0;
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string &n = names[i];
      const double d = s[i] - gt.at(n);
      if (n.rfind("rho", 0) == 0) ea = std::max(ea, std::fabs(d) * px);
      else if (n.rfind("theta", 0) == 0) eb = std::max(eb, vpMath::deg(std::fabs(std::remainder(d, 2 * M_PI))));
      else if (n == "mu") eb = std::fabs(s[i] / gt.at(n) - 1);
    }
    if (gt.count("xc")) {
      const size_t ix = std::find(names.begin(), names.end(), "xc") - names.begin();
      ea = px * std::hypot(s[ix] - gt.at("xc"), s[ix + 1] - gt.at("yc"));
    }
    a.push_back(ea), b.push_back(eb);
  }
};

volatile unsigned g_sink;  // keeps the reads below

/// Reads every pixel: the frame is then in the cache, as in the loop where
/// it was just rendered.
void warmUp(const vpImage<unsigned char> &I) {
  unsigned sum = 0;
  for (unsigned i = 0; i < I.getSize(); ++i) sum += I.bitmap[i];
  g_sink = sum;
}

/// Flushes the frame's cache lines: it then comes from memory, while the
/// trackers' own code and data stay where they are (warmUp first, so that
/// both trackers meet the same state whatever the previous one did).
void flushFrame(const vpImage<unsigned char> &I) {
  warmUp(I);
#if defined(__x86_64__) || defined(__i386__)
  for (unsigned i = 0; i < I.getSize(); i += 64) _mm_clflush(I.bitmap + i);
  _mm_mfence();
#endif
}

/// One run of both trackers over the frames, interleaved frame by frame,
/// each timed track preceded by `prepare` (the same cache state for both:
/// without it the one that runs second finds the frame in the cache).
struct Pass {
  std::vector<double> t_ours, t_bare;
  Errors e_ours, e_bare;
  size_t tracked = 0;
  unsigned restarts = 0;
};

}  // namespace

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_tracking SEQUENCE_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const Task task = loadTask(dir + "/task.yaml");
  const auto gt = readGroundTruth(dir + "/ground_truth.csv");
  const Primitive &primitive = task.scene.at(0);
  const bool is_sphere = std::holds_alternative<SpherePrimitive>(primitive);
  const vpCameraParameters cam = task.camera.pinhole();
  char path[4096];
  auto image = [&](size_t k) {
    vpImage<unsigned char> I;
    std::snprintf(path, sizeof path, "%s/image.%04zu.png", dir.c_str(), k);
    vpImageIo::read(I, path);
    return I;
  };
  std::vector<vpImage<unsigned char>> frames;
  for (size_t k = 0; k < gt.size(); ++k) frames.push_back(image(k));

  const TrackerSeed seed = seedFromGeometry(primitive, poseOf(gt[0]), cam, task.camera.width, task.camera.height);
  auto run = [&](void (*prepare)(const vpImage<unsigned char> &)) {
    Pass pass;
    auto ours = makeTracker(primitive, task.tracker, cam);
    BareVisp bare(task.tracker, cam, is_sphere);
    ours->init(frames[0], seed);
    bare.init(frames[0], seed);
    auto block_ours = makeFeatureBlock(primitive), block_bare = makeFeatureBlock(primitive);
    block_ours->setDesiredFromPose(*task.cdMo);
    block_bare->setDesiredFromPose(*task.cdMo);
    const auto base_names = block_ours->names();
    // No motion filter: the tracker alone, searching where the primitive was (as bare ViSP does).
    TrackGuide guide;
    guide.range = unsigned(task.tracker.range);
    for (size_t k = 1; k < frames.size(); ++k) {
      prepare(frames[k]);
      double t0 = cpuMicroseconds();
      try {
        ours->track(frames[k], guide);
      } catch (const TrackingLost &lost) {
        std::fprintf(stderr, "bench_tracking: primservo lost the %s at frame %zu: %s\n", is_sphere ? "sphere" : "cylinder",
                     k, lost.what());
        break;
      }
      pass.t_ours.push_back(cpuMicroseconds() - t0);
      prepare(frames[k]);
      t0 = cpuMicroseconds();
      bare.track(frames[k]);
      pass.t_bare.push_back(cpuMicroseconds() - t0);
      block_ours->setCurrentFromImage(ours->measurement());
      block_bare->setCurrentFromImage(bare.measurement());
      pass.e_ours.add(base_names, block_ours->current(), gt[k], cam.get_px());
      pass.e_bare.add(base_names, block_bare->current(), gt[k], cam.get_px());
      ++pass.tracked;
    }
    pass.restarts = ours->restarts();
    return pass;
  };
  // The frame in the cache (the loop's case: it was just rendered), then from memory.
  const Pass warm = run(warmUp);
  const Pass cold = run(flushFrame);

  const char *a_name = is_sphere ? "centre_px" : "rho_px";
  const char *b_name = is_sphere ? "mu_rel" : "theta_deg";
  auto stats = [&](const char *who, const std::vector<double> &t, const Errors &e) {
    std::printf("\"%s\": {\"track_us\": %.1f, \"%s_median\": %.4g, \"%s_max\": %.4g, \"%s_median\": %.4g, \"%s_max\": %.4g}", who,
                median(t), a_name, median(e.a), a_name, e.a.empty() ? 0.0 : *std::max_element(e.a.begin(), e.a.end()),
                b_name, median(e.b), b_name, e.b.empty() ? 0.0 : *std::max_element(e.b.begin(), e.b.end()));
  };
  std::printf("{\"primitive\": \"%s\", \"frames\": %zu, \"tracked\": %zu, ", is_sphere ? "sphere" : "cylinder", frames.size(),
              warm.tracked);
  stats("primservo", warm.t_ours, warm.e_ours);
  std::printf(", ");
  stats("visp", warm.t_bare, warm.e_bare);
  std::printf(", \"ratio\": %.3f, \"primservo_restarts\": %u", median(warm.t_ours) / median(warm.t_bare), warm.restarts);
  std::printf(", \"cold\": {\"tracked\": %zu, \"primservo_us\": %.1f, \"visp_us\": %.1f, \"ratio\": %.3f}}\n", cold.tracked,
              median(cold.t_ours), median(cold.t_bare), median(cold.t_ours) / median(cold.t_bare));
  return 0;
}
