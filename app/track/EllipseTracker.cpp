// An ellipse (a sphere's image, or an ellipse known only in the image) with
// ViSP's vpMeEllipse. Each frame the ellipse is moved to its prediction first
// when that is away from it. The sites are refined to sub-pixel and the
// ellipse fitted again; the fit is judged on the sites found for the part in
// view and on its residual. Partly out of the image, the ellipse is fitted to
// edges searched every degree of the part in view (its centre and axes rest on
// that part alone), and an arc too short for vpMeEllipse (under 120° of its
// parameter) is searched site by site (EllipseArcSearch) instead; so is a small
// ellipse (a dot, a semi-axis under 16 px), holding to its contour's polarity.
// A sphere's cut contour is fitted as a sphere's image (SphereImageFit).

#include <algorithm>
#include <cmath>

#include <visp3/me/vpMeEllipse.h>

#include "EllipseArcSearch.h"
#include "HalfContourFit.h"
#include "ImageGeometry.h"
#include "PixelEllipses.h"
#include "PixelLines.h"
#include "SphereImageFit.h"
#include "SubpixelEdges.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

constexpr double kRestartCentrePx = 1.0;       // restart ViSP's tracker beyond this gap to the refined centre
constexpr double kRestartSizeFraction = 0.02;  // or this relative gap in n20 + n02
constexpr double kResampleFraction = 0.8;      // full ellipse: resample when fewer sites than this fraction are left
constexpr double kMinVisibleFraction = 0.34;   // of the contour in view for vpMeEllipse (a third of its sites, over 120°)
constexpr double kMinArcFraction = 0.12;       // below this (of the parameter) the arc in view is too short to fit
constexpr int kMinArcSamples = 40;             // samples on a short arc, at least
constexpr int kDenseSamples = 360;             // partly in view: edges searched every degree of the contour
constexpr int kDenseSearchPx = 5;              // that near the ellipse
constexpr int kDensePasses = 8;                // searches around the latest fit, at most
constexpr double kDenseSettledPx = 0.05;       // until the centre moves less than this
constexpr double kDenseMargin = 2;             // px: an edge nearer the border may be the border's
constexpr int kArcSamples = 360;
constexpr double kSeedGapPx = 10.0;           // an initialised ellipse this far from its seed's centre took something else
constexpr double kRetryShapeFraction = 0.2;    // a whole ellipse this far from its predicted moments is searched again
constexpr double kStrayPx = 3, kStrayFraction = 0.5;  // a small ellipse's edge this far off its moved prediction is a stray
constexpr int kRobustPasses = 4;              // robustWholeFit's refits
constexpr double kRobustFloorPx = 1.0;        // no edge within this of the fit is dropped
// The semi-axis under which vpMeEllipse fails (its sites crowd): site by site.
// 12 px left mbt-depth/castel's 13 x 12 px port to it, and it lost 9 of 30 frames.
constexpr double kSmallEllipsePx = 16;
// A fit from a search within the configured range, tried when the gate would
// refuse a wide search's, is kept with this fraction of its contour's sites
// and its edges this near it (narrowFitHolds).
constexpr double kConfidentSiteFraction = 0.5, kConfidentResidualPx = 1.0;
// fitWithoutOneArc: the contour in kArcSectors sectors; an edge within
// kArcSupportPx of a fit supports it; a fit without an arc is taken when it
// holds kArcGainSites and kArcGainFraction of the edges more than the fit
// through all.
constexpr int kArcSectors = 8;
constexpr double kArcSupportPx = 1.0, kArcGainSites = 3, kArcGainFraction = 0.05;
// withoutStraightRun: edges within kRunPx of one straight line, at least
// kRunFraction of them (and kMinSites), are an occluder's edge, not the
// contour's, when the ellipse fitted without them passes more than
// kRunSagittaPx from the middle of their run (a contour's own arc that
// straight is flatter than that).
constexpr double kRunPx = 0.5, kRunFraction = 0.08, kRunSagittaPx = 1.5;
// Sites closer than this along the contour read much the same pixels: a
// small ellipse's contour holds no more sites than its length over this
// (judge's expected count). mire-2's dot, its contour 50 px long, was expected to hold
// 60, one per sample, and at a third of its contrast lost with 15.
constexpr double kMinSiteSpacingPx = 2;

/// How much of the contour is in the image (less the margin): the fraction of
/// its parameter, over every run in view (a large ellipse cut by a border
/// shows two arcs, one on each side of the cut).
struct VisibleArc {
  double fraction = 1;
  bool whole() const { return fraction >= 1; }
};

VisibleArc visibleArc(const PixelEllipse &e, unsigned width, unsigned height) {
  // The ellipse's bounding box, u ± 2 sqrt(n20), v ± 2 sqrt(n02) (the extents
  // of (p − c)ᵀ Σ⁻¹ (p − c) = 4), inside the margin: all of it is in view, and
  // the contour needs no sampling (the usual frame). A hair of slack keeps
  // the test on the safe side of the samples' rounding.
  const double half_u = 2 * std::sqrt(std::max(0.0, e.n20)) + 1e-6, half_v = 2 * std::sqrt(std::max(0.0, e.n02)) + 1e-6;
  if (e.u - half_u >= kBorderMargin && e.v - half_v >= kBorderMargin && e.u + half_u <= width - 1 - kBorderMargin &&
      e.v + half_v <= height - 1 - kBorderMargin)
    return VisibleArc{};
  int count = 0;
  for (int i = 0; i < kArcSamples; ++i) {
    const vpImagePoint p = e.at(2 * M_PI * i / kArcSamples);
    count += p.get_u() >= kBorderMargin && p.get_v() >= kBorderMargin && p.get_u() <= width - 1 - kBorderMargin &&
             p.get_v() <= height - 1 - kBorderMargin;
  }
  return {static_cast<double>(count) / kArcSamples};
}

/// Largest relative gap between the moments of ellipse a and those of b (n11
/// at the scale of n20 and n02).
double shapeGap(const ImageEllipse &a, const ImageEllipse &b) {
  const double scale = std::sqrt(std::fabs(b.n20 * b.n02));
  return std::max({std::fabs(a.n20 / b.n20 - 1), std::fabs(a.n02 / b.n02 - 1), std::fabs(a.n11 - b.n11) / scale});
}

/// Whether ellipse e lies within `reach_px` of `start` (its centre and each
/// semi-axis): what a search that far around start's contour can have found.
bool withinReach(const PixelEllipse &e, const PixelEllipse &start, double reach_px) {
  return std::hypot(e.u - start.u, e.v - start.v) <= reach_px && std::fabs(e.a - start.a) <= reach_px &&
         std::fabs(e.b - start.b) <= reach_px;
}

/// `count` points evenly spread in the parameter of the ellipse, with the unit
/// normals of the conic (p − c)ᵀ Σ⁻¹ (p − c) = 4 there: Σ⁻¹ (p − c).
std::vector<ArcSample> contourSamples(const PixelEllipse &e, int count) {
  const double det = e.n20 * e.n02 - e.n11 * e.n11;
  std::vector<ArcSample> samples;
  for (int k = 0; k < count; ++k) {
    ArcSample s;
    s.point = e.at(2 * M_PI * k / count);
    const double du = s.point.get_u() - e.u, dv = s.point.get_v() - e.v;
    const double nu = (e.n02 * du - e.n11 * dv) / det, nv = (-e.n11 * du + e.n20 * dv) / det;
    const double norm = std::hypot(nu, nv);
    if (!(norm > 0)) continue;
    s.nu = nu / norm, s.nv = nv / norm;
    samples.push_back(s);
  }
  return samples;
}

class EllipseTracker : public PrimitiveTracker {
 public:
  EllipseTracker(const TrackerSpec &settings, const vpCameraParameters &cam, EllipseModel model)
      : settings_(settings), cam_(cam), model_(model) {
    // In 3.5.0 the ellipse's sample step is an angle in degrees.
    configureMe(me_, settings, settings.ellipse_sample_step);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    ellipse_ = newEllipse();
    std::optional<ImageEllipse> by_sites;  // a small detected dot started site by site
    try {
      if (seed.ellipse_points.size() >= 5) {
        ellipse_->initTracking(I, seed.ellipse_points);
      } else if (seed.has_ellipse) {
        PixelEllipse e;
        e.u = seed.ellipse_center.get_u(), e.v = seed.ellipse_center.get_v();
        e.n20 = seed.n20, e.n11 = seed.n11, e.n02 = seed.n02;
        // A small dot is tracked site by site (trackShortArc), and so it
        // starts: vpMeEllipse (3.5.0) refused the handful of sites of dots of
        // ViSP-images/cube that detection found ("The points do not belong
        // to an ellipse!"), and its 10 px initial search from a 3.4 px dot
        // took the edges of the dots above and below it.
        if (minorSemiAxisPx(fromPixels(e)) < kSmallEllipsePx && !seed.exact)
          by_sites = fromPixels(e);
        else
          startAt(I, fromPixels(e), "initialisation failed", seed.exact ? 1 : me_.getRange());
      } else {
        throw TrackingLost("an ellipse needs five contour points or its moments to start");
      }
    } catch (const vpException &e) {
      throw TrackingLost("ellipse: initialisation failed (" + what(e) + ")");
    }
    if (by_sites) {
      measurement_ = {{}, *by_sites, {}};
      arc_ = visibleArc(toPixels(cam_, *by_sites), I.getWidth(), I.getHeight());
      polarity_ = contourPolarity(I, contourSamples(toPixels(cam_, *by_sites), 72));
      // The detection placed the contour within a pixel or two: searched no
      // farther than the dot's own radius (its neighbours on a target lie a
      // few radii away).
      TrackGuide still;
      still.predicted = measurement_;
      still.range = still.retry_range = static_cast<unsigned>(
          std::clamp(std::round(minorSemiAxisPx(*by_sites)), 2.0, static_cast<double>(me_.getRange())));
      trackShortArc(I, *by_sites, still);
    } else {
      whole_ = true;
      measure(I);
    }
    if (!by_sites && minorSemiAxisPx(*measurement_.ellipse) < kSmallEllipsePx) settleSmall(I);
    arc_ = visibleArc(toPixels(cam_, *measurement_.ellipse), I.getWidth(), I.getHeight());
    polarity_ = contourPolarity(I, contourSamples(toPixels(cam_, *measurement_.ellipse), 72));
    if (seed.has_ellipse && seed.ellipse_points.size() < 5) {
      // The moving edges must settle where the seed said: far from it, they
      // took something else (another contour, the image border).
      const PixelEllipse e = toPixels(cam_, *measurement_.ellipse);
      const double gap = std::hypot(e.u - seed.ellipse_center.get_u(), e.v - seed.ellipse_center.get_v());
      if (gap > kSeedGapPx)
        throw TrackingLost("ellipse: the tracker settled " + std::to_string(static_cast<int>(gap)) +
                           " px from where it was started: not the detected ellipse");
    }
  }

  void track(const vpImage<unsigned char> &I, const TrackGuide &guide) override {
    const ImageEllipse before = *measurement_.ellipse;
    const ImageEllipse predicted = guide.predicted && guide.predicted->ellipse ? *guide.predicted->ellipse : before;
    arc_ = visibleArc(toPixels(cam_, predicted), I.getWidth(), I.getHeight());
    if (arc_.fraction < kMinArcFraction)
      throw TrackingLost("ellipse: only " + std::to_string(static_cast<int>(100 * arc_.fraction)) +
                         " % of its contour in view");
    if (arc_.fraction < kMinVisibleFraction || minorSemiAxisPx(predicted) < kSmallEllipsePx) {
      trackShortArc(I, predicted, guide);
      return;
    }
    short_arc_ = false;
    const bool moved = cam_.get_px() * std::hypot(predicted.xc - before.xc, predicted.yc - before.yc) > kReplacePx ||
                       std::fabs((predicted.n20 + predicted.n02) / (before.n20 + before.n02) - 1) > kRestartSizeFraction;
    // Partly in view, the part in view changes with the image border: sample the contour again.
    const bool resample = moved || !arc_.whole() || !whole_;
    try {
      RangeFor range(me_, guide.range);
      if (resample) startAt(I, predicted, "", guide.range);
      else ellipse_->track(I);
    } catch (const std::exception &) {
      RangeFor range(me_, guide.retry_range);
      try {
        startAt(I, predicted, "lost", guide.retry_range);
      } catch (const TrackingLost &) {
        if (arc_.whole()) throw;
        trackShortArc(I, predicted, guide);  // vpMeEllipse refused the part in view: site by site
        return;
      }
    }
    const bool strays = measure(I);
    // Restart ViSP's tracker from the refined ellipse when it strays from it
    // (its whole-pixel sites bias its own fit: small ellipses slowly shrink
    // onto the shading), or when only an arc of a whole ellipse's sites is
    // left (a poorly conditioned fit): the contour is then sampled again.
    const bool one_arc = arc_.whole() && ellipse_->numberOfSignal() < kResampleFraction * ellipse_->getExpectedDensity();
    if (!resample && one_arc) {
      // The arc's fit is poorly conditioned (off by a pixel and more): start
      // again from the prediction, with the frame's search range, and measure.
      ++restarts_;
      RangeFor range(me_, guide.range);
      startAt(I, predicted, "restart failed", guide.range);
      measure(I);
    } else if (!resample && strays) {
      const ImageMeasurement refined = measurement_;
      ++restarts_;
      startAt(I, *refined.ellipse, "restart failed", 1);
      measurement_ = refined;
    }
    if (!resample && arc_.whole() && shapeGap(*measurement_.ellipse, predicted) > kRetryShapeFraction) {
      // Far from the predicted shape: the sites of a faint limb may have
      // followed the shading inside it (and a shape taken into the motion
      // filter would carry its change on into the next prediction). Search
      // again from the prediction; keep what agrees better with it, and let
      // the gate judge that.
      const Measured first = measured();
      const double first_gap = shapeGap(*first.measurement.ellipse, predicted);
      ++restarts_;
      RangeFor range(me_, guide.range);
      startAt(I, predicted, "restart failed", guide.range);
      measure(I);
      if (shapeGap(*measurement_.ellipse, predicted) > first_gap) restore(first);
    }
    if (refusedAfterWideSearch(guide, *measurement_.ellipse)) {
      const ImageMeasurement wide_measurement = measurement_;
      const SearchResult wide{*measurement_.ellipse, ellipse_->numberOfSignal(), residual_};
      ++restarts_;
      bool holds = false;
      try {
        RangeFor range(me_, settings_.range);
        startAt(I, predicted, "restart failed", settings_.range);
        measure(I);
        holds = narrowFitHolds(guide, predicted, {*measurement_.ellipse, ellipse_->numberOfSignal(), residual_}, wide,
                               arc_.fraction * 360.0 / settings_.ellipse_sample_step);
      } catch (const TrackingLost &) {
      }
      // Otherwise the wide fit is reported, and the gate refuses it.
      if (!holds) measurement_ = wide_measurement, residual_ = wide.residual_px;
    }
    judge(ellipse_->numberOfSignal(), expectedSites(*measurement_.ellipse, 360.0 / settings_.ellipse_sample_step));
  }

  ImageMeasurement measurement() const override { return measurement_; }
  unsigned restarts() const override { return restarts_; }

  void draw(vpImage<vpRGBa> &I, const vpColor &color) const override {
    if (short_arc_) {
      const PixelEllipse p = toPixels(cam_, *measurement_.ellipse);
      vpImagePoint c;
      c.set_uv(p.u, p.v);
      drawEllipse(I, c, p.n20, p.n11, p.n02, color, 2);
      drawSites(I, arc_sites_);
      return;
    }
    const vpColVector n = ellipse_->get_nij();
    drawEllipse(I, ellipse_->getCenter(), n[0], n[1], n[2], color, 2);
    drawSites(I, ellipse_->getMeList());
  }

 private:
  std::unique_ptr<vpMeEllipse> newEllipse() {
    auto e = std::make_unique<vpMeEllipse>();
    e->setMe(&me_);
    e->setDisplay(vpMeSite::NONE);
    return e;
  }

  ImageEllipse fromPixels(const PixelEllipse &p) const {
    const double px = cam_.get_px(), py = cam_.get_py();
    return {(p.u - cam_.get_u0()) / px, (p.v - cam_.get_v0()) / py, p.n20 / (px * px), p.n11 / (px * py),
            p.n02 / (py * py)};
  }

  /// (Re)starts the moving edges on the ellipse e.
  void startAt(const vpImage<unsigned char> &I, const ImageEllipse &e, const std::string &failure, unsigned init_range) {
    const PixelEllipse p = toPixels(cam_, e);
    vpColVector param(5);
    param[0] = p.u, param[1] = p.v, param[2] = p.n20, param[3] = p.n11, param[4] = p.n02;
    const VisibleArc arc = visibleArc(p, I.getWidth(), I.getHeight());
    auto fresh = newEllipse();
    try {
      fresh->setInitRange(init_range);
      // The whole contour even when part of it is out of view: vpMeEllipse
      // samples only what is in the image, and its arc mode (3.5.0) loses the
      // sites at the ends of the arc.
      fresh->initTracking(I, param);
    } catch (const vpException &error) {
      throw TrackingLost("ellipse: " + (failure.empty() ? what(error) : failure + " (" + what(error) + ")"));
    }
    ellipse_ = std::move(fresh);  // a start that fails leaves the tracker before it, not a half-made one
    whole_ = arc.whole();
  }

  /// Partly in view, the centre and the axes rest on the part in view alone:
  /// they are fitted to the edges every degree of the contour there (down to 3
  /// px from the border), not only to the moving-edge sites, and searched
  /// again around each new fit (where `start` is more than the search away
  /// from the edge, at the ends of a cut arc, the first search finds nothing).
  /// Returns `edges` when the search finds fewer.
  std::vector<vpImagePoint> edgesOfCutEllipse(const vpImage<unsigned char> &I, const ImageEllipse &start,
                                              std::vector<vpImagePoint> edges) const {
    ImageEllipse around = start;
    for (int pass = 0; pass < kDensePasses; ++pass) {
      std::vector<vpImagePoint> dense =
          edgesAlongNormals(I, contourSamples(toPixels(cam_, around), kDenseSamples), kDenseSearchPx, kDenseMargin,
                            polarityFor(around));
      if (dense.size() <= edges.size() / 2) break;
      edges = std::move(dense);
      const auto refit = fitCut(edges, around);
      if (!refit) break;
      const double moved = cam_.get_px() * std::hypot(refit->xc - around.xc, refit->yc - around.yc);
      around = *refit;
      if (moved < kDenseSettledPx) break;
    }
    return edges;
  }

  /// A small ellipse (a dot) started from a person's points is off by a
  /// good part of its size (an ellipse through six contour pixels of a dot
  /// 14 px wide): its moments then fall frame after frame, the motion filter
  /// takes that for a rate, and the true size fails the gate three frames
  /// on. Its edges are searched again around each new fit until it settles.
  void settleSmall(const vpImage<unsigned char> &I) {
    const auto edges = edgesOfCutEllipse(I, *measurement_.ellipse, {});
    if (const auto fitted = edges.size() >= kMinSites ? fitCut(edges, *measurement_.ellipse) : std::nullopt)
      measurement_.ellipse = *fitted;
  }

  /// Before the first fit of a whole contour searched site by site (a small
  /// ellipse), edges far from the predicted contour moved onto them (its
  /// centre to their median: a dot's shape changes little from frame to
  /// frame, its place a lot) are dropped: one stray edge of 28 doubled a
  /// dot's fitted width, and no trimming after that fit recovers.
  void dropStrays(std::vector<vpImagePoint> &edges, const ImageEllipse &predicted) const {
    if (edges.size() < kMinSites) return;
    std::vector<double> us, vs;
    for (const auto &e : edges) us.push_back(e.get_u()), vs.push_back(e.get_v());
    PixelEllipse moved = toPixels(cam_, predicted);
    moved.u = median(us), moved.v = median(vs);
    const double limit = std::max(kStrayPx, kStrayFraction * minorSemiAxisPx(predicted));
    std::vector<vpImagePoint> kept;
    for (const auto &e : edges)
      if (pixelDistance(moved, e) <= limit) kept.push_back(e);
    if (kept.size() >= kMinSites) edges = std::move(kept);
  }

  /// The polarity the searches around `e` hold to: a small ellipse's (its far
  /// side and what it lies on are within a search's reach, with the other
  /// sign); none for a larger one, whose shaded limb may be darker inside than
  /// 3 px outside (a sphere in the hand-held sequences).
  Polarity polarityFor(const ImageEllipse &e) const { return minorSemiAxisPx(e) < kSmallEllipsePx ? polarity_ : 0; }

  /// Whether the gate would refuse e, found by a search wider than the
  /// configured range: the motion filter, still unsure of the motion after a
  /// start, asked for a search that reaches the next contour (the castle's
  /// 12 px port at `--step 2` took its plate's edges, 40 px wide). The
  /// configured range is then searched around the prediction again.
  bool refusedAfterWideSearch(const TrackGuide &guide, const ImageEllipse &e) const {
    return guide.accepts && guide.range > static_cast<unsigned>(settings_.range) && !guide.accepts({{}, e, {}});
  }

  struct SearchResult {
    ImageEllipse ellipse;
    size_t sites = 0;
    double residual_px = 0;
  };

  /// Whether the fit of that search again (`narrow`, of about `expected`
  /// sites) holds against the wide search's: it lies within the configured
  /// range of the prediction, as a search that wide can have found; it holds
  /// more of the contour than the wide fit, and at least
  /// kConfidentSiteFraction of it; its edges lie closer to it, within
  /// kConfidentResidualPx; and the gate takes it. (The port: 53 sites of 60,
  /// 0.30 px, against 29 and 0.73 px. On a hand-held sphere cut by the border
  /// whose motion turned, the gate refused the wide fit, 22 sites of 43 at
  /// 1.95 px, and the search again found 25 at 1.87 px on the background,
  /// 47 px off the sphere.)
  bool narrowFitHolds(const TrackGuide &guide, const ImageEllipse &predicted, const SearchResult &narrow,
                      const SearchResult &wide, double expected) const {
    return narrow.sites > wide.sites && narrow.sites >= kConfidentSiteFraction * expected &&
           narrow.residual_px < wide.residual_px && narrow.residual_px <= kConfidentResidualPx &&
           withinReach(toPixels(cam_, narrow.ellipse), toPixels(cam_, predicted), settings_.range) &&
           guide.accepts({{}, narrow.ellipse, {}});
  }

  /// The smaller semi-axis of an ellipse, pixels (2 √λ_min of its n_ij).
  double minorSemiAxisPx(const ImageEllipse &e) const {
    const PixelEllipse p = toPixels(cam_, e);
    const double mean = (p.n20 + p.n02) / 2, gap = std::hypot((p.n20 - p.n02) / 2, p.n11);
    return 2 * std::sqrt(std::max(0.0, mean - gap));
  }

  /// The ellipse through the edges of a cut contour: OpenCV's general fit,
  /// or for a sphere its three-parameter image (the cone tangent to it),
  /// started from `start` (SphereImageFit.h: on half an arc or less the
  /// general fit's width along the cut is free to drift).
  std::optional<ImageEllipse> fitCut(const std::vector<vpImagePoint> &edges, const ImageEllipse &start) const {
    if (model_ == EllipseModel::sphere) return fitSphereImage(edges, cam_, start);
    return fitEllipse(edges, cam_, EllipseSolver::opencv);
  }

  /// The arc in view searched site by site, the ellipse fitted to the edges
  /// found; ViSP's tracker is started again once enough of the contour is back
  /// in view.
  void trackShortArc(const vpImage<unsigned char> &I, const ImageEllipse &predicted, const TrackGuide &guide) {
    const ImageEllipse before = *measurement_.ellipse;
    ArcFit fit = searchAndFit(I, predicted, guide.range, guide.retry_range);
    // A small dot far from its last shape: the prediction overshot (the dot
    // stopped after a jerk) and part of the search found nothing of it, or
    // something else. Searched again around where it was; the shape nearer
    // the last one is kept.
    // Then, as for a jerk out of rest (a search range still narrow), around
    // the prediction as wide as allowed.
    auto offShape = [&](const ArcFit &f) { return !f.fitted || shapeGap(*f.fitted, before) > kRetryShapeFraction; };
    auto keepNearer = [&](ArcFit &&again) {
      if (again.fitted && (!fit.fitted || shapeGap(*again.fitted, before) < shapeGap(*fit.fitted, before)))
        fit = std::move(again);
    };
    if (arc_.whole() && minorSemiAxisPx(before) < kSmallEllipsePx && offShape(fit)) {
      ++restarts_;
      keepNearer(searchAndFit(I, before, guide.range, guide.retry_range));
      if (offShape(fit)) keepNearer(searchAndFit(I, predicted, guide.retry_range, guide.retry_range));
    }
    if (fit.fitted && refusedAfterWideSearch(guide, *fit.fitted)) {
      ArcFit narrow = searchAndFit(I, predicted, settings_.range, settings_.range);
      if (narrow.fitted && narrowFitHolds(guide, predicted, {*narrow.fitted, narrow.found.sites.size(), residualOf(narrow)},
                                          {*fit.fitted, fit.found.sites.size(), residualOf(fit)},
                                          arc_.fraction * narrow.samples))
        ++restarts_, fit = std::move(narrow);
    }
    if (!fit.fitted)
      throw TrackingLost("ellipse: no ellipse fits the " + std::to_string(fit.found.edges.size()) + " edges of the " +
                         std::to_string(static_cast<int>(100 * arc_.fraction)) + " % of its contour in view");
    residual_ = residualOf(fit);
    measurement_ = {{}, *fit.fitted, {}};
    arc_sites_ = std::move(fit.found.sites);
    short_arc_ = true;
    whole_ = false;  // the next frame with enough contour in view starts ViSP's tracker again
    judge(static_cast<unsigned>(arc_sites_.size()), expectedSites(*measurement_.ellipse, static_cast<double>(fit.samples)));
  }

  /// How many sites the part of e in view holds, sampled `samples` times
  /// round: no more than its length over kMinSiteSpacingPx.
  double expectedSites(const ImageEllipse &e, double samples) const {
    const PixelEllipse p = toPixels(cam_, e);
    // Ramanujan's perimeter of an ellipse of semi-axes a and b.
    const double perimeter = M_PI * (3 * (p.a + p.b) - std::sqrt((3 * p.a + p.b) * (p.a + 3 * p.b)));
    return arc_.fraction * std::min(samples, perimeter / kMinSiteSpacingPx);
  }

  struct ArcFit {
    ArcEdges found;
    std::optional<ImageEllipse> fitted;
    size_t samples = 0;
  };

  /// The median distance of a fit's edges to it, pixels.
  double residualOf(const ArcFit &fit) const {
    const PixelEllipse result = toPixels(cam_, *fit.fitted);
    std::vector<double> distances;
    for (const auto &e : fit.found.edges) distances.push_back(pixelDistance(result, e));
    return median(distances);
  }

  /// The contour around `start` searched site by site `range` wide (`retry`
  /// wide when too few edges answer), the ellipse fitted to the edges,
  /// searched densely around the fit and fitted again.
  ArcFit searchAndFit(const vpImage<unsigned char> &I, const ImageEllipse &start, unsigned range_px, unsigned retry_px) {
    const PixelEllipse p = toPixels(cam_, start);
    if (!(p.n20 * p.n02 - p.n11 * p.n11 > 0)) throw TrackingLost("ellipse: degenerate prediction");
    // Samples over the whole contour; the search skips those out of view.
    const std::vector<ArcSample> samples = contourSamples(
        p, std::max(static_cast<int>(std::ceil(360.0 / settings_.ellipse_sample_step)),
                    static_cast<int>(std::ceil(kMinArcSamples / arc_.fraction))));
    ArcFit fit;
    fit.samples = samples.size();
    {
      RangeFor range(me_, range_px);
      fit.found = searchArc(I, me_, samples, kBorderMargin, polarityFor(start));
    }
    if (fit.found.edges.size() < kMinSites && retry_px > range_px) {
      RangeFor range(me_, retry_px);
      fit.found = searchArc(I, me_, samples, kBorderMargin, polarityFor(start));
    }
    if (arc_.whole()) dropStrays(fit.found.edges, start);
    fit.fitted = fit.found.edges.size() >= kMinSites ? fitCut(fit.found.edges, start) : std::nullopt;
    if (fit.fitted) {
      fit.found.edges = edgesOfCutEllipse(I, *fit.fitted, std::move(fit.found.edges));
      fit.fitted = fitCut(fit.found.edges, *fit.fitted);
    }
    return fit;
  }

  /// Enough sites for the part in view (`expected` of them), and a good fit.
  void judge(unsigned sites, double expected) const {
    if (sites < std::max<double>(kMinSites, settings_.min_site_fraction * expected))
      throw TrackingLost("ellipse: only " + std::to_string(sites) + " moving-edge sites on the " +
                         std::to_string(static_cast<int>(100 * arc_.fraction)) + " % of its contour in view (expected about " +
                         std::to_string(static_cast<int>(expected)) + ")");
    if (residual_ > settings_.max_residual_px)
      throw TrackingLost("ellipse: the edge does not fit an ellipse (median residual " + std::to_string(residual_) +
                         " px)");
  }

  /// How many of `edges` lie within kArcSupportPx of e.
  size_t arcSupport(const ImageEllipse &e, const std::vector<vpImagePoint> &edges) const {
    const PixelEllipse p = toPixels(cam_, e);
    return static_cast<size_t>(std::count_if(edges.begin(), edges.end(),
                                             [&](const vpImagePoint &q) { return pixelDistance(p, q) <= kArcSupportPx; }));
  }

  /// An occluder or a neighbouring contour spoils one arc of a contour, and
  /// the fit through all the edges is pulled towards it. The contour is cut
  /// into kArcSectors sectors round the fit's centre; the ellipse fitted
  /// without one sector, or two or three side by side, that most of all the edges lie
  /// on is returned when it holds clearly more of them than the fit through
  /// all (kArcGainSites and kArcGainFraction), nothing otherwise.
  std::optional<ImageEllipse> fitWithoutOneArc(const std::vector<vpImagePoint> &edges, const ImageEllipse &all) const {
    if (edges.size() < 4 * kMinSites) return std::nullopt;
    const PixelEllipse centre = toPixels(cam_, all);
    std::vector<int> sector(edges.size());
    for (size_t i = 0; i < edges.size(); ++i) {
      const double angle = std::atan2(edges[i].get_v() - centre.v, edges[i].get_u() - centre.u);
      sector[i] = std::min(kArcSectors - 1, static_cast<int>((angle + M_PI) / (2 * M_PI) * kArcSectors));
    }
    const size_t base = arcSupport(all, edges);
    std::optional<ImageEllipse> best;
    size_t best_support = base;
    std::vector<vpImagePoint> kept;
    for (int width = 1; width <= 3; ++width)
      for (int s = 0; s < kArcSectors; ++s) {
        kept.clear();
        for (size_t i = 0; i < edges.size(); ++i) {
          const int offset = (sector[i] - s + kArcSectors) % kArcSectors;
          if (offset >= width) kept.push_back(edges[i]);
        }
        if (kept.size() < 3 * kMinSites) continue;
        const auto fit = fitEllipse(kept, cam_, EllipseSolver::normal_equations);
        if (!fit) continue;
        const size_t supported = arcSupport(*fit, edges);
        if (supported > best_support) best = fit, best_support = supported;
      }
    const double needed = std::max<double>(kArcGainSites, kArcGainFraction * edges.size());
    if (!best || best_support < base + needed) return std::nullopt;
    return best;
  }

  /// An occluder across a drawn ellipse whose side has the contour's polarity
  /// (a dark bar over mire-2's white disc on black) gives the sites that
  /// search its hidden arc a straight edge, a chord inside the contour. The
  /// line most of `edges` lie on (within kRunPx) is that chord when it holds
  /// kRunFraction of them and the ellipse fitted without them passes farther
  /// than kRunSagittaPx from the middle of their run and holds as many edges
  /// as the fit through all: those edges leave `edges` and that ellipse is
  /// returned. Nothing otherwise (edges kept).
  std::optional<ImageEllipse> withoutStraightRun(std::vector<vpImagePoint> &edges, const ImageEllipse &all) const {
    const size_t needed = std::max<size_t>(kMinSites, static_cast<size_t>(std::ceil(kRunFraction * edges.size())));
    if (edges.size() < 4 * kMinSites) return std::nullopt;
    // A chord that pulls the fit leaves edges off it (the chord's, or the
    // arc's it pulled the fit from); a contour that all lies on its fit has
    // none to look for (and the search below is the costly part).
    if (edges.size() - arcSupport(all, edges) < needed) return std::nullopt;
    const auto run = bestSupportedLine(cam_, edges, ImageLine{0, 0}, kRunPx, 4.0, needed);
    if (!run || support(cam_, *run, edges, kRunPx) < needed) return std::nullopt;
    const LineDistance to_run(cam_, *run);
    std::vector<vpImagePoint> on, off;
    for (const auto &p : edges) (to_run(p) <= kRunPx ? on : off).push_back(p);
    if (off.size() < 3 * kMinSites) return std::nullopt;
    const auto without = fitEllipse(off, cam_, EllipseSolver::normal_equations);
    if (!without || arcSupport(*without, edges) < arcSupport(all, edges)) return std::nullopt;
    const auto ends = extentAlong(cam_, *run, on);
    vpImagePoint middle;
    middle.set_uv(0.5 * (ends[0].get_u() + ends[1].get_u()), 0.5 * (ends[0].get_v() + ends[1].get_v()));
    if (pixelDistance(toPixels(cam_, *without), middle) <= kRunSagittaPx) return std::nullopt;
    edges = std::move(off);
    return without;
  }

  /// The ellipse through a whole contour's edges (without an occluder's
  /// straight edge among them: withoutStraightRun; or through all but one arc
  /// of them: fitWithoutOneArc), those beyond 3 robust sigmas (and
  /// kRobustFloorPx) of the fit dropped and the fit made again until the kept
  /// set stays (at most kRobustPasses). An occluder across a drawn ellipse
  /// puts its own straight edge among the sites (mire-2's disc under a dark
  /// bar sliding over a fifth of it: 2.4 px off, frame by frame, while
  /// tracked; over a quarter, 14 px with the robust passes alone, whose first
  /// fit the bar pulled). Last, where an occluder leaves only part of the
  /// contour with edges, an edge the fit bends to reach is dropped
  /// (withoutUnsupportedEdges). Not for a sphere, whose faint shaded limb
  /// scatters its sites: dropping them cost the hand-held sphere 0.3 px on its
  /// worst frame.
  std::optional<ImageEllipse> robustWholeFit(std::vector<vpImagePoint> &edges) const {
    auto fitted = fitEllipse(edges, cam_, EllipseSolver::normal_equations);
    // Not on a small ellipse (a dot, fitted so at its start): there an
    // eighth of the contour is a few pixels, its edges' scatter a large part
    // of its size, and a fit without three eighths of it is free to stretch.
    // mire-2's dot at 1.5 times its size (33 edges, semi-axes 15 and 12 px):
    // such a fit held three edges more within 1 px, 26 px long, and the dot
    // was logged 4.7 px off, then lost.
    const bool small = fitted && minorSemiAxisPx(*fitted) < kSmallEllipsePx;
    if (fitted && !small) {
      if (auto without = withoutStraightRun(edges, *fitted)) fitted = without;
    }
    if (fitted && !small) {
      if (auto without = fitWithoutOneArc(edges, *fitted)) fitted = without;
    }
    for (int pass = 0; pass < kRobustPasses && fitted; ++pass) {
      const PixelEllipse e = toPixels(cam_, *fitted);
      std::vector<double> gaps;
      for (const auto &p : edges) gaps.push_back(pixelDistance(e, p));
      const double limit = std::max(3 * 1.4826 * median(gaps), kRobustFloorPx);
      std::vector<vpImagePoint> kept;
      for (size_t k = 0; k < edges.size(); ++k)
        if (gaps[k] <= limit) kept.push_back(edges[k]);
      if (kept.size() == edges.size() || kept.size() < kMinSites) break;
      auto refit = fitEllipse(kept, cam_, EllipseSolver::normal_equations);
      if (!refit) break;
      edges = std::move(kept);
      fitted = refit;
    }
    if (fitted) {
      if (auto without = withoutUnsupportedEdges(edges, *fitted, cam_, settings_.ellipse_sample_step, kRobustFloorPx))
        fitted = without;
    }
    return fitted;
  }

  /// The ellipse through the edges of a contour the image border cuts: a
  /// drawn ellipse's without an occluder's straight edge among them, and
  /// without an edge the fit bends to reach (as robustWholeFit); a sphere's
  /// as its image.
  std::optional<ImageEllipse> robustCutFit(std::vector<vpImagePoint> &edges, const ImageEllipse &start) const {
    auto fitted = fitCut(edges, start);
    if (!fitted || model_ != EllipseModel::general) return fitted;
    // (Each rule's own fit is the normal equations'; the cut contour's is fitted again as such.)
    if (auto without = withoutStraightRun(edges, *fitted)) fitted = fitCut(edges, *without).value_or(*without);
    if (auto without = withoutUnsupportedEdges(edges, *fitted, cam_, settings_.ellipse_sample_step, kRobustFloorPx))
      fitted = fitCut(edges, *without).value_or(*without);
    return fitted;
  }

  /// ViSP's ellipse, then its sites refined to sub-pixel and the ellipse fitted
  /// again. Returns whether ViSP's own ellipse strays from the refined one.
  bool measure(const vpImage<unsigned char> &I) {
    const vpImagePoint c = ellipse_->getCenter();
    const vpColVector n = ellipse_->get_nij();
    PixelEllipse visp;
    visp.u = c.get_u(), visp.v = c.get_v(), visp.n20 = n[0], visp.n11 = n[1], visp.n02 = n[2];
    const ImageEllipse tracked = fromPixels(visp);
    measurement_ = {{}, tracked, {}};
    residual_ = 0;
    const double det = n[0] * n[2] - n[1] * n[1];
    if (!(det > 0)) throw TrackingLost("ellipse: degenerate (its moments are not those of an ellipse)");
    auto &edges = edges_;  // kept from frame to frame: no allocation once warm
    edges.clear();
    for (const auto &me_site : ellipse_->getMeList()) {
      if (me_site.getState() != vpMeSite::NO_SUPPRESSION) continue;
      const vpImagePoint site(me_site.get_ifloat(), me_site.get_jfloat());
      // Normal of the conic (p − c)ᵀ Σ⁻¹ (p − c) = 4 at p: Σ⁻¹ (p − c).
      const double du = site.get_u() - c.get_u(), dv = site.get_v() - c.get_v();
      double nu = (n[2] * du - n[1] * dv) / det, nv = (-n[1] * du + n[0] * dv) / det;
      const double norm = std::hypot(nu, nv);
      if (norm <= 0) continue;
      if (auto refined = refineEdgePoint(I, site, nu / norm, nv / norm, 3, BeyondBorder::refuse, BlurredLevels::as_sharp)) edges.push_back(*refined);
    }
    if (!arc_.whole()) edges = edgesOfCutEllipse(I, tracked, std::move(edges));
    // A whole contour is well conditioned: the normal equations do, cheaper than OpenCV's SVD.
    const auto fitted = !arc_.whole()                  ? robustCutFit(edges, tracked)
                        : model_ == EllipseModel::general ? robustWholeFit(edges)
                                                          : fitEllipse(edges, cam_, EllipseSolver::normal_equations);
    const PixelEllipse result = toPixels(cam_, fitted ? *fitted : tracked);
    auto &distances = distances_;
    distances.clear();
    for (const auto &p : edges) distances.push_back(pixelDistance(result, p));
    residual_ = medianInPlace(distances);
    if (!fitted) return false;
    measurement_.ellipse = *fitted;
    const double centre_gap = cam_.get_px() * std::hypot(fitted->xc - tracked.xc, fitted->yc - tracked.yc);
    const double size_gap = std::fabs((fitted->n20 + fitted->n02) / (tracked.n20 + tracked.n02) - 1);
    return centre_gap > kRestartCentrePx || size_gap > kRestartSizeFraction;
  }

  /// A frame's measurement and its residual, restored after a restart that measured worse.
  struct Measured {
    ImageMeasurement measurement;
    double residual_px;
  };
  Measured measured() const { return {measurement_, residual_}; }
  void restore(const Measured &m) { measurement_ = m.measurement, residual_ = m.residual_px; }

  TrackerSpec settings_;
  vpCameraParameters cam_;
  EllipseModel model_;
  Polarity polarity_ = 0;  ///< which side of the contour is brighter, from the first frame
  vpMe me_;
  ImageMeasurement measurement_;
  std::unique_ptr<vpMeEllipse> ellipse_;
  VisibleArc arc_;
  bool whole_ = true;  ///< the moving edges sample the whole contour (else an arc)
  bool short_arc_ = false;       ///< this frame's arc was searched site by site (no vpMeEllipse)
  std::list<vpMeSite> arc_sites_;  ///< the sites of that search
  double residual_ = 0;
  unsigned restarts_ = 0;
  std::vector<vpImagePoint> edges_;  ///< measure()'s working buffers
  std::vector<double> distances_;
};

}  // namespace

std::unique_ptr<PrimitiveTracker> makeEllipseTracker(const TrackerSpec &settings, const vpCameraParameters &cam,
                                                     EllipseModel model) {
  return std::make_unique<EllipseTracker>(settings, cam, model);
}

}  // namespace primservo
