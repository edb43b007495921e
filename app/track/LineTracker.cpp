// Straight edges with ViSP's vpMeLine: one for a line, two for a cylinder's
// limbs, four for a square's edges. Each frame the edges are moved to the
// predicted line first when it is away from them (fast motion), searched,
// searched once more with a wider range when that fails, refined to
// sub-pixel, and judged on the fit: enough sites for the length of the line
// that is in view, and a small residual. A line that leaves the view partly
// keeps being tracked on what is left of it. Sites split between two edges
// keep the line most of them lie on where the search expected it; a fit from
// a wide search that looks unlike the line is searched again narrow; a
// cylinder's limbs must keep the angle between them from frame to frame.
// The geometry of lines against pixels is in PixelLines.h.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/me/vpMeLine.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureLine.h>

#include "ImageGeometry.h"
#include "LimbPair.h"
#include "LineProfiles.h"
#include "PixelLines.h"
#include "SubpixelEdges.h"
#include "TrackerParts.h"
#include "visp_ext/LineConvention.h"

namespace primservo {
namespace {

constexpr double kWeakSiteFraction = 0.4;  // of the median site strength: weaker sites are not this edge
constexpr double kOutlierPx = 2.0;  // a refined site farther than this (and 3 robust sigmas) from the fit is dropped
constexpr double kSupportPx = 1.0;  // an edge point this near a line supports it
constexpr double kMaxConvergenceChangeDeg = 4.0;  // a cylinder's limbs' angle between them, per frame
// Sites split between two edges: the one kept lies this near the prediction,
// or turned this little from it (fast motion shifts a line, not its angle).
constexpr double kConsensusNearPx = 2.0, kConsensusTurnDeg = 1.0;
// And it holds this fraction of the sites at least (the split cases: 38-70 %;
// 6 of 35 sites of a hand-held line at --step 3, 75 px a frame, lay on its
// parallel distractor).
constexpr double kMinConsensusFraction = 1.0 / 3;
// Sites off the consensus that ran on past its end: this fraction of them lie
// beyond the ends of its sites (continuesPastItsEnd).
constexpr double kMinBeyondEndFraction = 0.7;
// A fit is kept while its angle is known within kMaxAngleSigmaDeg (one standard
// error), its sites' scatter taken as at least kMinScatterPx (kMinVispScatterPx for
// ViSP's own whole-pixel sites).
constexpr double kMaxAngleSigmaDeg = 1.5, kMinScatterPx = 0.2, kMinVispScatterPx = 0.5;
// The edge template (LineProfiles.h): a line is placed where its template fits
// when that is within kMaxTemplateShiftPx of the sites' fit. The template is
// learnt again on a sharp frame (the line moved less than kSharpMotionPx since
// the frame before and its match found less than kBlurredPx of blur) once the
// line moved kRelearnShiftPx since, or kRelearnFrames frames after. ViSP's
// sites farther than kFollowPx from the measured line are moved onto it.
constexpr double kMaxTemplateShiftPx = 4.0, kSharpMotionPx = 3.0, kBlurredPx = 1.5, kFollowPx = 0.5;
constexpr double kRelearnShiftPx = 3.0;
// The blur a template match may find beyond the line's motion since the frame
// before: the lens's and the sampling's blur differ a little between frames.
constexpr double kBlurSlackPx = 1.0;
constexpr int kRelearnFrames = 10;
// A re-detected candidate is the lost line when its profile's mismatch to the
// line's template is under kMaxMismatch (√(1 − R²)) and its contrast within
// a factor kMaxGainRatio of the template's.
constexpr double kMaxMismatch = 0.35, kMaxGainRatio = 2.5;
// A started line lies within the first search's range of its seed, and this
// much more (px): the sites' refinement and the fit move it a little further.
constexpr double kStartSlackPx = 3.0;
// How many standard errors bound a line's grey step (looksLikeAnyStep).
constexpr double kStepSigmas = 3.0;
// A tracked line's look is in doubt beyond kDoubtfulMismatch or a contrast off
// the template's by kDoubtfulGainRatio (its frames on the line: 0.05-0.2, gain
// 0.9-1.3; castel's roof edge on the bricks above it: 0.25, gain 1.7).
constexpr double kDoubtfulMismatch = 0.2, kDoubtfulGainRatio = 1.5;

class LinesTracker : public PrimitiveTracker {
 public:
  LinesTracker(size_t count, const TrackerSpec &settings, const vpCameraParameters &cam)
      : count_(count), settings_(settings), cam_(cam) {
    configureMe(me_, settings, settings.sample_step);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    if (seed.lines.size() != count_)
      throw TrackingLost("expected " + std::to_string(count_) + " seed lines, got " + std::to_string(seed.lines.size()));
    // A start that fails keeps the look learnt before it: the next
    // re-detections judge their candidates by it. (A hand-held cylinder
    // variant re-detected with a limb its start then refused learnt that
    // frame's look, and the cylinder, found again three frames later, was
    // refused by it to the end of the re-detection budget.)
    const auto looks = std::make_tuple(templates_, frames_since_learnt_, learnt_at_, steps_, step_at_);
    try {
      startFrom(I, seed);
    } catch (...) {
      std::tie(templates_, frames_since_learnt_, learnt_at_, steps_, step_at_) = looks;
      throw;
    }
  }

  /// init's work: the moving edges started on the seed lines, measured and judged.
  void startFrom(const vpImage<unsigned char> &I, const TrackerSeed &seed) {
    lines_.clear();
    templates_.assign(count_, std::nullopt);
    frames_since_learnt_.assign(count_, 0);
    learnt_at_.assign(count_, ImageLine{});
    steps_.assign(count_, std::nullopt);
    step_at_.assign(count_, ImageLine{});
    blur_.assign(count_, -1.0);
    previous_.clear();
    for (size_t k = 0; k < count_; ++k) {
      lines_.push_back(newLine());
      // A seed from the geometry is exact; one from a person or a detection may be a few pixels off.
      start(I, k, seed.lines[k][0], seed.lines[k][1], "initialisation failed", seed.exact ? 1 : me_.getRange());
    }
    // The seed says where the line is: sites split between it and another
    // edge within the first search keep the line where the seed put it, as
    // on a tracked frame around the prediction (measureLine). On mbt/cube at
    // half size the sheet's faint edge, given by points on it, had half its
    // sites on the cube's base edge beside it, and the fit between them lay
    // 9.9 px and 8° off.
    measurement_.lines.resize(lines_.size());
    residuals_.resize(lines_.size());
    for (size_t k = 0; k < count_; ++k) {
      expected_ = lineThrough(cam_, seed.lines[k][0], seed.lines[k][1]);
      measureLine(I, k);
      // The fit passes within the first search's reach of the seed's middle,
      // or it is not what the seed pointed at: on a defocused frame of
      // mbt/cube the sheet's faint edge gave ViSP no site, its sites went to
      // the cube's base edge, and the fit through them ran 19-38 px from the
      // task's points, and was tracked there. (A seed turned about its edge
      // crosses it near its middle: its ends may be far from it.)
      if (!seed.exact) {
        vpImagePoint middle;
        middle.set_uv(0.5 * (seed.lines[k][0].get_u() + seed.lines[k][1].get_u()),
                      0.5 * (seed.lines[k][0].get_v() + seed.lines[k][1].get_v()));
        const double off = pixelDistance(cam_, measurement_.lines[k], middle);
        const double reach = me_.getRange() + kStartSlackPx;
        if (off > reach)
          throw TrackingLost("line " + std::to_string(k) + ": initialisation failed (the edge found lies " +
                             std::to_string(static_cast<int>(std::lround(off))) + " px from where it was started, beyond the first search's " +
                             std::to_string(static_cast<int>(std::lround(reach))) + " px)");
      }
      expected_.reset();
      learnTemplate(I, k);
      learnStep(I, k);
      followMeasurement(k);
    }
    // The placed limb's sites may find only a short stretch of it: their fit
    // is judged as it is on the frames after (a hand-held variant's, 6 sites
    // over 30 px, was logged 5.2° off). A limb or line seen by the detection is
    // not: judged at its start, 8 frames of hand-held lines well within 0.2 px
    // were refused.
    if (count_ == 2 && seed.placed_line >= 0) judgeAngle(static_cast<size_t>(seed.placed_line));
    // A cylinder's limb placed by the lost cylinder's width (not seen) is found
    // by the first search; found farther from the other limb's angle than a
    // cylinder's limbs converge, it is another edge (a hand-held variant: 18°
    // off, 32 px from the limb, and tracked there).
    if (count_ == 2 && seed.placed_line >= 0) {
      const double apart = vpMath::deg(std::fabs(std::remainder(measurement_.lines[0].theta - measurement_.lines[1].theta, M_PI)));
      if (apart > kMaxLimbAngleDeg)
        throw TrackingLost("cylinder: the limb placed by its width was found " + std::to_string(static_cast<int>(std::lround(apart))) +
                           " deg off the other (a cylinder's limbs converge by " +
                           std::to_string(static_cast<int>(kMaxLimbAngleDeg)) + " deg at most)");
    }
  }

  void track(const vpImage<unsigned char> &I, const TrackGuide &guide) override {
    const ImageMeasurement before = measurement_;
    previous_ = before.lines;
    for (int &frames : frames_since_learnt_) ++frames;
    visible_px_.resize(count_);
    residuals_.resize(count_);
    for (size_t k = 0; k < lines_.size(); ++k) {
      const ImageLine predicted =
          guide.predicted && guide.predicted->lines.size() == count_ ? guide.predicted->lines[k] : before.lines[k];
      vpImagePoint a, b;
      lines_[k]->getExtremities(a, b);
      // The prediction out of view while the line was in view: the camera may
      // have turned back at the border, the constant-velocity prediction
      // overshooting. Only where the line was is searched then, and what is
      // found must look like the line across its width (its edge template):
      // the next edge with its contrast there (a parallel bar beside a line
      // that left) is a loss, not the line.
      auto segment = projectOnLine(cam_, predicted, a, b);
      const bool predicted_in_view = clipToImage(segment[0], segment[1], I.getWidth(), I.getHeight(), kBorderMargin) &&
                                     vpImagePoint::distance(segment[0], segment[1]) >= kMinVisibleLinePx;
      const bool judge_by_looks = !predicted_in_view && templates_[k].has_value();
      if (!predicted_in_view) {
        segment = projectOnLine(cam_, before.lines[k], a, b);
        const bool in_view = clipToImage(segment[0], segment[1], I.getWidth(), I.getHeight(), kBorderMargin);
        if (in_view && vpImagePoint::distance(a, b) < kMinVisibleLinePx && vpImagePoint::distance(segment[0], segment[1]) < kMinVisibleLinePx)
          // In the image, but ViSP's sites have shrunk to a stretch too short
          // to be a line (a faint edge whose sites were dropped one by one).
          throw TrackingLost("line " + std::to_string(k) + ": its sites span only " +
                             std::to_string(static_cast<int>(std::lround(vpImagePoint::distance(a, b)))) + " px (" +
                             std::to_string(static_cast<int>(kMinVisibleLinePx)) + " at least)");
        if (!judge_by_looks || !in_view || vpImagePoint::distance(segment[0], segment[1]) < kMinVisibleLinePx)
          throw TrackingLost("line " + std::to_string(k) + ": out of view");
      }
      visible_px_[k] = vpImagePoint::distance(segment[0], segment[1]);
      // Where to search, in turn, until a fit holds: around the prediction;
      // around where the line was (the camera turned back: a constant-velocity
      // prediction overshoots); around the prediction within the configured
      // range, when the first search was wider (castel's roof at `--step 3`:
      // both wide searches scattered the sites over the edge and the bricks
      // above it, 9 px of median residual); around the prediction, as wide as
      // allowed; the same with the contrast let change as much as a sudden
      // change of motion blur changes it. The sites keep their contrast sign in
      // all of them (an edge of the opposite contrast is not this one).
      struct Attempt {
        const ImageLine *target;
        unsigned range;
        Contrast contrast;
      };
      const unsigned narrow = static_cast<unsigned>(settings_.range);
      const unsigned back_range = std::max(guide.range, narrow * 2);
      std::vector<Attempt> attempts =
          predicted_in_view ? std::vector<Attempt>{{&predicted, guide.range, Contrast::steady},
                                                   {&before.lines[k], back_range, Contrast::steady},
                                                   {&predicted, narrow, Contrast::steady},
                                                   {&predicted, guide.retry_range, Contrast::steady},
                                                   {&predicted, guide.retry_range, Contrast::blur_changed}}
                            : std::vector<Attempt>{{&before.lines[k], back_range, Contrast::steady}};
      if (predicted_in_view && guide.range <= narrow) attempts.erase(attempts.begin() + 2);  // the first was that
      const vpMeLine snapshot(*lines_[k]);
      std::string failure;
      bool held = false, first = true, held_first = false;
      for (const auto &attempt : attempts) {
        if (!first) lines_[k] = std::make_unique<vpMeLine>(snapshot);
        try {
          searchLine(I, k, before.lines[k], attempt.target, attempt.range, attempt.contrast, segment);
          if (judge_by_looks && !looksLikeItself(I, k))
            throw TrackingLost("line " + std::to_string(k) +
                               ": out of view (predicted; what lies where it was does not look like it)");
          held = true;
          held_first = first;
          break;
        } catch (const TrackingLost &lost) {
          failure = lost.what();
        } catch (const vpException &e) {
          failure = "line " + std::to_string(k) + ": " + what(e);
        }
        first = false;
      }
      if (!held) throw TrackingLost(failure);
      // A first search wider than the configured range may take the sites onto
      // the next edge of the same contrast: the motion model's 24 px on a
      // slowly moving view took castel's roof edge onto the roof's bricks 20 px
      // above it, whose look across the edge differs from the line's (its
      // template) but not enough to be refused. When the fit's look is in
      // doubt, the search is made again over the configured range and the fit
      // that looks more like the line is kept (a wider search could find a
      // parallel bar that looks like it: none is tried).
      if (held_first && predicted_in_view && guide.range > narrow) {
        const double wide_mismatch = mismatchToTemplate(I, k);
        if (wide_mismatch > kDoubtfulMismatch) {
          const LineAttempt wide = saveAttempt(k);
          double narrow_mismatch = INFINITY;
          try {
            lines_[k] = std::make_unique<vpMeLine>(snapshot);
            searchLine(I, k, before.lines[k], &predicted, narrow, Contrast::steady, segment);
            narrow_mismatch = mismatchToTemplate(I, k);
          } catch (const TrackingLost &) {
          } catch (const vpException &) {
          }
          if (!(narrow_mismatch < wide_mismatch && narrow_mismatch <= kMaxMismatch)) restoreAttempt(k, wide);
        }
      }
      learnTemplate(I, k);
      learnStep(I, k);
      followMeasurement(k);
    }
    judgeConvergence(before);
  }

  ImageMeasurement measurement() const override { return measurement_; }

  /// A single line only: a cylinder's limb or a square's side out of its
  /// gate is refused as before (on the hand-held variants, letting limbs that
  /// looked right through put a cylinder 20-70 px off where a quarter of it
  /// was in view).
  bool looksLikeItself(const vpImage<unsigned char> &I) const override {
    if (count_ != 1 || !knowsAppearance()) return false;
    for (size_t k = 0; k < count_; ++k)
      if (!templates_[k] || !looksLikeItself(I, k, /*unknown=*/false)) return false;
    return true;
  }

  std::optional<bool> judgeLook(const vpImage<unsigned char> &I) const override {
    if (count_ != 1) return std::nullopt;
    return lookOf(I, 0);
  }

  bool knowsAppearance() const override {
    return std::any_of(templates_.begin(), templates_.end(), [](const auto &t) { return t.has_value(); });
  }

  /// Each candidate line must fit one of the lines' templates over its whole
  /// width (compareWithTemplate): the same contrast, and a profile the
  /// template explains (mismatch under kMaxMismatch, contrast within a factor
  /// kMaxGainRatio). Nothing when no template could judge any of them.
  std::optional<bool> resembles(const vpImage<unsigned char> &I, const TrackerSeed &candidate) const override {
    if (candidate.lines.size() != count_) return std::nullopt;
    bool judged = false;
    for (const auto &segment : candidate.lines) {
      const ImageLine line = lineThrough(cam_, segment[0], segment[1]);
      std::vector<vpImagePoint> sites;
      const double length = vpImagePoint::distance(segment[0], segment[1]);
      const int count = std::max(2, static_cast<int>(length / settings_.sample_step));
      for (int i = 0; i <= count; ++i) {
        vpImagePoint p;
        p.set_uv(segment[0].get_u() + (segment[1].get_u() - segment[0].get_u()) * i / count,
                 segment[0].get_v() + (segment[1].get_v() - segment[0].get_v()) * i / count);
        sites.push_back(p);
      }
      std::optional<double> best;  // the smallest mismatch over the templates that could judge
      for (size_t k = 0; k < count_; ++k) {
        if (!templates_[k]) continue;
        // Across the line the way the template was learnt: its contrast has a side.
        ImageLine aligned = line;
        alignLineToReference(aligned.rho, aligned.theta, learnt_at_[k].rho, learnt_at_[k].theta);
        const auto fit = compareWithTemplate(I, cam_, aligned, sites, *templates_[k]);
        if (!fit) continue;
        const bool contrast_alike = fit->gain > 1 / kMaxGainRatio && fit->gain < kMaxGainRatio;
        const double mismatch = contrast_alike ? fit->mismatch : std::numeric_limits<double>::infinity();
        if (!best || mismatch < *best) best = mismatch;
      }
      if (!best) {
        // No template: a line is still known by its step across it.
        if (!looksLikeAnyStep(I, line, segment)) return false;
        continue;  // too little of it in view, or too little known, to say
      }
      judged = true;
      if (*best > kMaxMismatch) return false;
    }
    if (!judged) return std::nullopt;
    return true;
  }

  /// Whether a candidate `line` over `segment` steps across as one of the
  /// lines with no template may (LinesTracker::learnStep): a sheet's 10-grey
  /// edge under noise, too noisy to learn its template from, was re-detected
  /// on a cube's edge beside it, 25 times stronger, and tracked there. The
  /// line's step is known to kStepSigmas standard errors: a candidate whose
  /// step is more than kMaxGainRatio times as large as it may be, or less
  /// than 1/kMaxGainRatio as small, or of the other sign where the line's is
  /// sure, or no step at all (noise that Canny strung into a segment), is not
  /// it. True when no such line knows its step.
  bool looksLikeAnyStep(const vpImage<unsigned char> &I, const ImageLine &line,
                        const std::array<vpImagePoint, 2> &segment) const {
    bool known = false;
    for (size_t k = 0; k < count_; ++k) {
      if (templates_[k] || !steps_[k]) continue;
      ImageLine aligned = line;
      alignLineToReference(aligned.rho, aligned.theta, step_at_[k].rho, step_at_[k].theta);
      const auto step = greyStepAcross(I, cam_, aligned, segment[0], segment[1]);
      if (!step) continue;
      known = true;
      const GreyStep &mine = *steps_[k];
      const double most = std::fabs(mine.mean) + kStepSigmas * mine.error;
      const double least = std::max(0.0, std::fabs(mine.mean) - kStepSigmas * mine.error);
      const double size = std::fabs(step->mean);
      const bool sure_sign = least > 0;
      if (size <= kStepSigmas * step->error) continue;                  // no step there
      if (sure_sign && (step->mean > 0) != (mine.mean > 0)) continue;   // the other contrast
      if (size > kMaxGainRatio * most || size < least / kMaxGainRatio) continue;
      return true;
    }
    return !known;
  }

  /// Line k's grey step across it, while it has no template (learnTemplate
  /// failed: too few of its sites refined to an edge).
  void learnStep(const vpImage<unsigned char> &I, size_t k) {
    if (templates_[k]) return;
    vpImagePoint a, b;
    lines_[k]->getExtremities(a, b);
    if (const auto step = greyStepAcross(I, cam_, measurement_.lines[k], a, b)) {
      steps_[k] = step;
      step_at_[k] = measurement_.lines[k];
    }
  }

  void draw(vpImage<vpRGBa> &I, const vpColor &color) const override {
    const double reach = 2.0 * (I.getWidth() + I.getHeight()) / cam_.get_px();
    for (size_t k = 0; k < lines_.size(); ++k) {
      vpImagePoint a = linePoint(cam_, measurement_.lines[k], -reach), b = linePoint(cam_, measurement_.lines[k], reach);
      if (clipToImage(a, b, I.getWidth(), I.getHeight(), 0)) vpImageDraw::drawLine(I, a, b, color, 2);
      drawSites(I, lines_[k]->getMeList());
    }
  }

 private:
  std::unique_ptr<vpMeLine> newLine() {
    auto line = std::make_unique<vpMeLine>();
    line->setMe(&me_);
    line->setDisplay(vpMeSite::NONE);
    // Both sides of a line may have the same grey level (3.5.0 throws then).
    line->computeRhoSignFromIntensity(false);
    return line;
  }

  /// Moves the moving-edge sites of a line from where it was (`from`) onto the
  /// predicted line (`to`): each site to its orthogonal projection, its normal
  /// turned with the line. The sites keep their places along the edge (no
  /// resampling, which would reach into a square's corners).
  void moveSites(vpMeLine &line, const ImageLine &from, const ImageLine &to) const {
    const double tilt = wrapAngle(to.theta - from.theta);
    // The sites' normals are turned the other way than θ. ViSP's own
    // convention says the same way (a site searches along (sin α, cos α) in
    // (i, j), and vpMeLine sets α = atan2(a, b) for its line a i + b j + c = 0,
    // so α follows θ modulo π), but turned so, over compare-trackers' variants
    // 1-8 the cylinder lost 16 of its 304 frames and two fresh rows went onto
    // another object: which sign is right, and why the other tracks better, is
    // open (README, Notes for those who carry it on).
    const double turn = std::fabs(tilt) < M_PI / 2 ? -tilt : -wrapAngle(tilt - M_PI);
    for (auto &site : line.getMeList()) {
      vpImagePoint p(site.ifloat, site.jfloat);
      const auto moved = projectOnLine(cam_, to, p, p);
      site.ifloat = moved[0].get_i();
      site.jfloat = moved[0].get_j();
      site.i = static_cast<int>(std::lround(site.ifloat));
      site.j = static_cast<int>(std::lround(site.jfloat));
      // (turnSiteNormal keeps its contrast's sign across ViSP's mask wrap:
      // Castle-simu's roof edge, nearly horizontal, lost every site without.)
      if (std::fabs(turn) > vpMath::rad(1.0)) turnSiteNormal(site, turn);
    }
  }

  /// (Re)starts line k's moving edges on the segment a–b, the first search
  /// `init_range` wide; throws TrackingLost with `failure`.
  void start(const vpImage<unsigned char> &I, size_t k, const vpImagePoint &a, const vpImagePoint &b,
             const std::string &failure, unsigned init_range) {
    try {
      lines_[k] = newLine();
      lines_[k]->setInitRange(init_range);
      lines_[k]->initTracking(I, a, b);
    } catch (const vpException &e) {
      throw TrackingLost("line " + std::to_string(k) + ": " + (failure.empty() ? "" : failure + " (") + what(e) +
                         (failure.empty() ? "" : ")"));
    }
  }

  /// A fit is kept while enough sites support it for the length in view and
  /// they lie on it: not a fraction of the sites the line started with.
  void judgeLine(const vpImage<unsigned char> &I, size_t k) const {
    const double expected = visible_px_[k] / settings_.sample_step;
    const unsigned sites = lines_[k]->numberOfSignal();
    if (sites < std::max<double>(kMinSites, settings_.min_site_fraction * expected))
      throw TrackingLost("line " + std::to_string(k) + ": only " + std::to_string(sites) + " moving-edge sites on the " +
                         std::to_string(static_cast<int>(visible_px_[k])) + " px in view (expected about " +
                         std::to_string(static_cast<int>(expected)) + ")");
    // Too few of ViSP's sites refined to an edge for a fit of their own: the
    // line is ViSP's, and it stands only where the line's template says its
    // sites are on the line (a blurred limb at --step 3, ramps too wide to
    // refine, ViSP's line 0.5 px off). Without a template that says so they
    // are not the line: the shading inside a limb that had left the image,
    // found by a wide search the frame after a re-detection (no template learnt
    // by the border), 26 sites and one edge, 8.7 px off and logged tracked.
    const size_t supporting = k < line_inliers_.size() ? line_inliers_[k].size() : 0;
    if (supporting < kMinSites && !sitesLookLikeTheLine(I, k))
      throw TrackingLost("line " + std::to_string(k) + ": only " + std::to_string(supporting) + " of its " +
                         std::to_string(sites) + " moving-edge sites lie on an edge, and they do not look like the line");
    if (residuals_[k] > settings_.max_residual_px)
      throw TrackingLost("line " + std::to_string(k) + ": the edge does not fit a line (median residual " +
                         std::to_string(residuals_[k]) + " px)");
    judgeAngle(k);
  }

  /// A short stretch of edge with scattered sites does not fix the line's
  /// angle: the fit's standard error σ √(12 / N) / L (N sites over L px, σ
  /// their robust scatter) must stay under kMaxAngleSigmaDeg (a cylinder's
  /// limb with only its end in view, 10 sites over 45 px beside the cap,
  /// tilted 6° off). 1.5°: over the hand-held sequences 1° left three times
  /// as many cylinder frames untracked, 2° let more tilted limbs through.
  /// Where too few sites refined for a fit of their own the line is ViSP's,
  /// and it is judged on ViSP's sites, whole pixels, their scatter taken as
  /// kMinVispScatterPx at least: an occluder crossing ViSP-images/line left
  /// a fragment of 20 px whose line, 7.5° off, went unjudged and was logged
  /// tracked.
  void judgeAngle(size_t k) const {
    if (k >= line_inliers_.size()) return;
    const ImageLine &line = measurement_.lines[k];
    const bool visp_line = line_inliers_[k].size() < kMinSites;
    std::vector<vpImagePoint> visp_sites;
    double sigma = std::max(1.4826 * residuals_[k], kMinScatterPx);
    if (visp_line) {
      std::vector<double> gaps;
      const LineDistance to_line(cam_, line);
      for (const auto &site : lines_[k]->getMeList())
        if (site.getState() == vpMeSite::NO_SUPPRESSION) {
          visp_sites.emplace_back(site.ifloat, site.jfloat);
          gaps.push_back(to_line(visp_sites.back()));
        }
      if (!gaps.empty()) sigma = std::max(1.4826 * medianInPlace(gaps), kMinVispScatterPx);
    }
    const auto &points = visp_line ? visp_sites : line_inliers_[k];
    if (points.size() < 2) return;
    const auto extent = extentAlong(cam_, line, points);
    const double span = std::max(vpImagePoint::distance(extent[0], extent[1]), 1.0);
    const double angle_sigma = sigma * std::sqrt(12.0 / points.size()) / span;
    if (angle_sigma > vpMath::rad(kMaxAngleSigmaDeg))
      throw TrackingLost("line " + std::to_string(k) + ": its " + std::to_string(points.size()) + " sites over " +
                         std::to_string(static_cast<int>(span)) + " px do not fix its angle (±" +
                         std::to_string(vpMath::deg(angle_sigma)) + " deg)");
  }

  /// ViSP's lines, then their sites refined to sub-pixel and the lines fitted again.
  void measure(const vpImage<unsigned char> &I) {
    measurement_.lines.resize(lines_.size());
    residuals_.resize(lines_.size());
    for (size_t k = 0; k < lines_.size(); ++k) {
      measureLine(I, k);
      learnTemplate(I, k);
      followMeasurement(k);
    }
  }

  void measureLine(const vpImage<unsigned char> &I, size_t k) {
    vpFeatureLine feature;
    vpFeatureBuilder::create(feature, cam_, *lines_[k]);
    const ImageLine tracked{feature.getRho(), feature.getTheta()};
    visp_lines_.resize(count_);
    blur_.resize(count_, -1.0);
    visp_lines_[k] = tracked;
    // The line's unit normal in pixels: (cos θ / px, sin θ / py), normalised.
    double nu = std::cos(tracked.theta) / cam_.get_px(), nv = std::sin(tracked.theta) / cam_.get_py();
    const double norm = std::hypot(nu, nv);
    nu /= norm;
    nv /= norm;
    // Sites much weaker than the line's typical edge are on something else
    // (texture past the end of a limb): they go before the fit.
    // (Buffers kept from line to line and frame to frame: no allocation once warm.)
    auto &sites = lines_[k]->getMeList();
    strengths_.clear();
    for (const auto &site : sites)
      if (site.getState() == vpMeSite::NO_SUPPRESSION) strengths_.push_back(std::fabs(site.convlt));
    const double weak = kWeakSiteFraction * medianInPlace(strengths_);
    auto &edges = edges_;
    auto &sources = sources_;
    edges.clear();
    sources.clear();
    for (auto &site : sites) {
      if (site.getState() != vpMeSite::NO_SUPPRESSION) continue;
      if (std::fabs(site.convlt) < weak) {
        site.setState(vpMeSite::M_ESTIMATOR);
        continue;
      }
      if (auto refined = refineEdgePoint(I, vpImagePoint(site.get_ifloat(), site.get_jfloat()), nu, nv)) {
        edges.push_back(*refined);
        sources.push_back(&site);
      }
    }
    auto fitted = fitLine(edges, cam_, tracked);
    // The refit tilted off ViSP's line by edges on something else (an end,
    // texture) that its outlier pass kept: the line more edges lie on wins,
    // refitted on them.
    if (fitted && support(cam_, tracked, edges, kSupportPx) > support(cam_, *fitted, edges, kSupportPx)) {
      consensus_.clear();
      const LineDistance to_tracked(cam_, tracked);
      for (const auto &p : edges)
        if (to_tracked(p) <= kSupportPx) consensus_.push_back(p);
      fitted = fitLine(consensus_, cam_, tracked);
    }
    ImageLine result = fitted ? *fitted : tracked;
    // Sites split between two edges (along part of the line another edge came
    // within the search range with a contrast nearer the sites' last one, which
    // is what ViSP 3.5.0's sites take): the fit lies between the two, its median
    // site over a pixel off. The line most edges lie on wins, refitted on them,
    // when it lies where the search expected the line (within kConsensusNearPx
    // of the prediction over the sites' extent, or parallel to it within
    // kConsensusTurnDeg, and nearer than that fit): castel's roof and picture
    // frame, 0.05-1.5 px from it; a fast hand-held limb 20 px from it and
    // parallel. A weak limb's scattered sites over texture, or sites split
    // between a fast line and a distractor, also put a line through many of
    // them, turned 2.6-9.5° from the prediction: taken, such lines put
    // hand-held limbs 4-5° off and on the distractor (fresh variants 9-16).
    if (fitted && expected_ && medianDistance(cam_, result, edges, sorted_) > kSupportPx) {
      const std::array<vpImagePoint, 2> extent = extentAlong(cam_, result, edges);
      if (auto consensus = bestSupportedLine(cam_, edges, *expected_, kSupportPx, 2.0 * settings_.sample_step, kMinSites);
          consensus && support(cam_, *consensus, edges, kSupportPx) > support(cam_, result, edges, kSupportPx) &&
          support(cam_, *consensus, edges, kSupportPx) >= kMinConsensusFraction * edges.size() &&
          (lineGap(cam_, *expected_, *consensus, extent) <= kConsensusNearPx ||
           std::fabs(std::remainder(consensus->theta - expected_->theta, M_PI)) <= vpMath::rad(kConsensusTurnDeg)) &&
          (lineGap(cam_, *expected_, *consensus, extent) < lineGap(cam_, *expected_, result, extent) ||
           continuesPastItsEnd(*consensus, result, edges, extent))) {
        // The other edge's sites leave the line (ViSP drops them) and the fit.
        const LineDistance to_consensus(cam_, *consensus);
        size_t kept = 0;
        for (size_t i = 0; i < edges.size(); ++i) {
          if (to_consensus(edges[i]) > kSupportPx) {
            sources[i]->setState(vpMeSite::M_ESTIMATOR);
            continue;
          }
          edges[kept] = edges[i];
          sources[kept++] = sources[i];
        }
        edges.resize(kept);
        sources.resize(kept);
        if (auto refit = fitLine(edges, cam_, tracked)) result = *refit;
      }
    }
    auto &distances = distances_;
    distances.clear();
    const LineDistance to_fit(cam_, result);
    for (const auto &p : edges) distances.push_back(to_fit(p));
    sorted_.assign(distances.begin(), distances.end());
    residuals_[k] = medianInPlace(sorted_);
    // The sites that support the fit, for the template.
    inliers_.clear();
    blur_[k] = -1;
    const double inlier = std::max(kOutlierPx, 3 * 1.4826 * residuals_[k]);
    if (fitted)
      for (size_t i = 0; i < edges.size(); ++i)
        if (distances[i] <= inlier) inliers_.push_back(edges[i]);
    line_inliers_.resize(count_);
    line_inliers_[k] = inliers_;
    if (placeOnTemplate(I, k, result)) {
      const LineDistance to_result(cam_, result);
      for (size_t i = 0; i < edges.size(); ++i) distances[i] = to_result(edges[i]);
    }
    measurement_.lines[k] = result;
    // Sites far off the fit (texture past the end of the edge, another edge)
    // are dropped from ViSP's line: its extent then follows the edge itself.
    const double limit = std::max(kOutlierPx, 3 * 1.4826 * residuals_[k]);
    for (size_t i = 0; i < sources.size(); ++i)
      if (distances[i] > limit) sources[i]->setState(vpMeSite::M_ESTIMATOR);
  }

  /// Whether the consensus is the line and the rest of the sites ran on past
  /// its end onto another edge that continues it at an angle (Castle-simu's
  /// tower edge, the edge of a block below it nearly in line and then turning
  /// away: the fit between the two, then the line lost). Most of the sites lie
  /// on the consensus and fewer than half on the fit; those off the consensus
  /// lie beyond its ends (kMinBeyondEndFraction of them, and kMinSites at
  /// least: an edge), not among its sites (scattered sites over texture: up
  /// to 67 % of them, 7 sites, over compare-trackers' sequences at --step 1
  /// and 3; the tower's 12 of 16); and the consensus lies no farther
  /// than kConsensusNearPx beyond the fit from the prediction (the fit between
  /// the two edges is nearer to a prediction made from the frames it pulled).
  bool continuesPastItsEnd(const ImageLine &consensus, const ImageLine &fit, const std::vector<vpImagePoint> &edges,
                           const std::array<vpImagePoint, 2> &extent) const {
    const size_t n = edges.size();
    const PointsOffLine off = pointsOffLine(cam_, consensus, edges, kSupportPx);
    return 2 * support(cam_, consensus, edges, kSupportPx) > n && 2 * support(cam_, fit, edges, kSupportPx) < n &&
           off.beyond >= kMinSites && off.beyond >= kMinBeyondEndFraction * off.off &&
           lineGap(cam_, *expected_, consensus, extent) <= lineGap(cam_, *expected_, fit, extent) + kConsensusNearPx;
  }

  /// The sites' line `line` (fitted on inliers_) placed where its edge's
  /// template fits best: the sites find the edge, the template places it (a
  /// blurred or weak edge's sites stray by pixels, and the gradient peak of a
  /// blurred shaded limb lies inside it). True when the line was replaced.
  bool placeOnTemplate(const vpImage<unsigned char> &I, size_t k, ImageLine &line) {
    if (inliers_.empty() || !templates_[k]) return false;
    const auto extent = extentAlong(cam_, line, inliers_);
    const auto ends = projectOnLine(cam_, line, extent[0], extent[1]);
    // Motion blur is no longer than the motion over the frame interval (the
    // exposure is at most that long): on a slow real frame a template learnt
    // against another background must not explain the change as 6 px of blur
    // and move the line by one or two pixels.
    double max_blur = EdgeTemplate::kMaxBlurPx;
    if (previous_.size() == count_)
      max_blur = std::min(max_blur, std::max(pixelDistance(cam_, previous_[k], ends[0]),
                                             pixelDistance(cam_, previous_[k], ends[1])) + kBlurSlackPx);
    const auto matched = matchEdgeTemplate(I, cam_, line, inliers_, *templates_[k], max_blur);
    if (!matched) return false;
    // The match stays near the sites' fit (it refines it; it does not move to
    // another edge): within kMaxTemplateShiftPx at the middle of the sites'
    // extent, twice that at its ends. A match may turn the line about its
    // middle more than it may shift it: where the sites' own fit is the one
    // turned (fresh variant 14's limb at frame 22: the fit 2.6° off, the match
    // within 0.3°, 4.15 px apart at one end), a bound at the ends alone
    // refused the right line.
    vpImagePoint middle;
    middle.set_uv(0.5 * (ends[0].get_u() + ends[1].get_u()), 0.5 * (ends[0].get_v() + ends[1].get_v()));
    if (pixelDistance(cam_, matched->line, middle) > kMaxTemplateShiftPx ||
        std::max(pixelDistance(cam_, matched->line, ends[0]), pixelDistance(cam_, matched->line, ends[1])) >
            2 * kMaxTemplateShiftPx)
      return false;
    line = matched->line;
    blur_[k] = matched->blur;
    return true;
  }

  /// ViSP's sites moved onto the measured line when they lie off it (the
  /// template placed it elsewhere): the next search starts from the edge, not
  /// from where the sites strayed to (on a weak limb they drift inwards,
  /// frame after frame, to the shading's gradient).
  void followMeasurement(size_t k) {
    vpImagePoint a, b;
    lines_[k]->getExtremities(a, b);
    if (lineGap(cam_, visp_lines_[k], measurement_.lines[k], {a, b}) > kFollowPx)
      moveSites(*lines_[k], visp_lines_[k], measurement_.lines[k]);
  }

  /// Learns line k's edge template again on a sharp frame (the line moved
  /// little since the frame before, and its match found little blur) once it
  /// moved kRelearnShiftPx in the image since the last time, or every
  /// kRelearnFrames frames: its appearance follows the view.
  void learnTemplate(const vpImage<unsigned char> &I, size_t k) {
    const ImageLine &line = measurement_.lines[k];
    vpImagePoint a, b;
    lines_[k]->getExtremities(a, b);
    if (templates_[k]) {
      if (blur_[k] >= kBlurredPx) return;
      if (previous_.size() == count_ && lineGap(cam_, previous_[k], line, {a, b}) >= kSharpMotionPx) return;
      if (frames_since_learnt_[k] < kRelearnFrames && lineGap(cam_, learnt_at_[k], line, {a, b}) < kRelearnShiftPx) return;
    }
    if (auto learnt = learnEdgeTemplate(I, cam_, line, inliers_)) {
      templates_[k] = std::move(learnt);
      frames_since_learnt_[k] = 0;
      learnt_at_[k] = line;
    }
  }

  /// A cylinder's limbs converge to its axis's vanishing point: the angle
  /// between them changes slowly as the camera moves (not at all when it
  /// turns about its optical axis). One limb taken by another edge turns on
  /// its own: a hand-held variant's limb went 8.9° off in one frame, under
  /// the innovation gate's 9.75°, while the other held, and was logged tracked.
  void judgeConvergence(const ImageMeasurement &before) const {
    if (count_ != 2 || before.lines.size() != 2) return;
    auto between = [](const ImageMeasurement &m) { return std::remainder(m.lines[0].theta - m.lines[1].theta, M_PI); };
    const double change = vpMath::deg(std::fabs(std::remainder(between(measurement_) - between(before), M_PI)));
    if (change > kMaxConvergenceChangeDeg)
      throw TrackingLost("cylinder: the angle between its limbs changed by " + std::to_string(change).substr(0, 4) +
                         " deg in one frame (at most " + std::to_string(static_cast<int>(kMaxConvergenceChangeDeg)) +
                         "): one limb is on another edge");
  }

  /// One search of line k: its sites moved from where it was (`from`) to
  /// `target` when that is away, searched `range` wide, refined, fitted and
  /// judged (throws TrackingLost, or ViSP's exception).
  void searchLine(const vpImage<unsigned char> &I, size_t k, const ImageLine &from, const ImageLine *target,
                  unsigned range, Contrast contrast, const std::array<vpImagePoint, 2> &segment) {
    RangeFor search(me_, range, contrast);
    if (lineGap(cam_, from, *target, segment) > kReplacePx) moveSites(*lines_[k], from, *target);
    lines_[k]->track(I);
    expected_ = *target;
    measureLine(I, k);
    expected_.reset();
    judgeLine(I, k);
  }

  /// What one search of line k left: its moving edges and its measurement.
  struct LineAttempt {
    vpMeLine line;
    ImageLine measured, visp;
    double residual, blur;
    std::vector<vpImagePoint> inliers;
  };
  LineAttempt saveAttempt(size_t k) const {
    return {*lines_[k], measurement_.lines[k], visp_lines_[k], residuals_[k], blur_[k], line_inliers_[k]};
  }
  void restoreAttempt(size_t k, const LineAttempt &a) {
    lines_[k] = std::make_unique<vpMeLine>(a.line);
    measurement_.lines[k] = a.measured;
    visp_lines_[k] = a.visp;
    residuals_[k] = a.residual;
    blur_[k] = a.blur;
    line_inliers_[k] = a.inliers;
    inliers_ = a.inliers;
  }

  /// How unlike its template line k as measured now looks across its width
  /// (compareWithTemplate's mismatch; infinite for a contrast unlike the
  /// template's, 0 when nothing can say).
  double mismatchToTemplate(const vpImage<unsigned char> &I, size_t k) const {
    if (!templates_[k] || k >= line_inliers_.size()) return 0;
    ImageLine aligned = measurement_.lines[k];
    alignLineToReference(aligned.rho, aligned.theta, learnt_at_[k].rho, learnt_at_[k].theta);
    const auto fit = compareWithTemplate(I, cam_, aligned, line_inliers_[k], *templates_[k]);
    if (!fit) return 0;
    auto within = [&](double ratio) { return fit->gain > 1 / ratio && fit->gain < ratio; };
    if (!within(kMaxGainRatio)) return INFINITY;
    // A contrast in doubt makes the look in doubt, whatever the profile's shape.
    return within(kDoubtfulGainRatio) ? fit->mismatch : std::max(fit->mismatch, 2 * kDoubtfulMismatch);
  }

  /// Whether ViSP's sites of line k, at ViSP's line, fit the line's template
  /// over its width as a re-detected candidate must (false with no template
  /// or too little in view to say).
  bool sitesLookLikeTheLine(const vpImage<unsigned char> &I, size_t k) const {
    if (!templates_[k]) return false;
    std::vector<vpImagePoint> sites;
    for (const auto &site : lines_[k]->getMeList())
      if (site.getState() == vpMeSite::NO_SUPPRESSION) sites.emplace_back(site.get_ifloat(), site.get_jfloat());
    ImageLine aligned = measurement_.lines[k];
    alignLineToReference(aligned.rho, aligned.theta, learnt_at_[k].rho, learnt_at_[k].theta);
    const auto fit = compareWithTemplate(I, cam_, aligned, sites, *templates_[k]);
    return fit && fit->gain > 1 / kMaxGainRatio && fit->gain < kMaxGainRatio && fit->mismatch <= kMaxMismatch;
  }

  /// Whether line k as measured now fits its own template over its width
  /// (compareWithTemplate), as a re-detected candidate must.
  /// `unknown`: the answer when it cannot say (no template, too little in view).
  bool looksLikeItself(const vpImage<unsigned char> &I, size_t k, bool unknown = true) const {
    return lookOf(I, k).value_or(unknown);
  }

  /// looksLikeItself's judgement, nothing when it cannot say (no template, too little in view).
  std::optional<bool> lookOf(const vpImage<unsigned char> &I, size_t k) const {
    if (!templates_[k] || k >= line_inliers_.size()) return std::nullopt;
    ImageLine aligned = measurement_.lines[k];
    alignLineToReference(aligned.rho, aligned.theta, learnt_at_[k].rho, learnt_at_[k].theta);
    const auto fit = compareWithTemplate(I, cam_, aligned, line_inliers_[k], *templates_[k]);
    if (!fit) return std::nullopt;
    return fit->gain > 1 / kMaxGainRatio && fit->gain < kMaxGainRatio && fit->mismatch <= kMaxMismatch;
  }

  size_t count_;
  TrackerSpec settings_;
  vpCameraParameters cam_;
  vpMe me_;
  ImageMeasurement measurement_;
  std::vector<std::unique_ptr<vpMeLine>> lines_;
  std::vector<double> visible_px_, residuals_;
  // measureLine's working buffers.
  std::vector<double> strengths_, distances_, sorted_;
  std::vector<vpImagePoint> edges_, inliers_, consensus_;
  std::vector<std::vector<vpImagePoint>> line_inliers_;  // each line's inliers_ this frame
  // Each line's edge template (learnt on a sharp frame), frames since, the lines of the frame before.
  std::vector<std::optional<EdgeTemplate>> templates_;
  std::vector<int> frames_since_learnt_;
  std::vector<ImageLine> learnt_at_;  // where each line was when its template was learnt
  std::vector<std::optional<GreyStep>> steps_;  // each line's grey step across it, while it has no template
  std::vector<ImageLine> step_at_;             // where it was measured (the step's sign has a side)
  std::vector<double> blur_;          // the blur each line's template match found this frame (-1: none)
  std::vector<ImageLine> visp_lines_;  // ViSP's own lines this frame
  std::vector<ImageLine> previous_;
  std::optional<ImageLine> expected_;  // where this search expected the line (measureLine)
  std::vector<vpMeSite *> sources_;
};

}  // namespace

std::unique_ptr<PrimitiveTracker> makeLinesTracker(size_t count, const TrackerSpec &settings,
                                                   const vpCameraParameters &cam) {
  return std::make_unique<LinesTracker>(count, settings, cam);
}

}  // namespace primservo
