// Straight edges with ViSP's vpMeLine: one for a line, two for a cylinder's
// limbs, four for a square's edges. Each frame the edges are moved to the
// predicted line first when it is away from them (fast motion), searched,
// searched once more with a wider range when that fails, refined to
// sub-pixel, and judged on the fit: enough sites for the length of the line
// that is in view, and a small residual. A line that leaves the view partly
// keeps being tracked on what is left of it.

#include <cmath>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/me/vpMeLine.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureLine.h>

#include "ImageGeometry.h"
#include "SubpixelEdges.h"
#include "TrackerParts.h"
#include "visp_ext/LineConvention.h"

namespace primservo {
namespace {

vpImagePoint linePoint(const vpCameraParameters &cam, const ImageLine &l, double t) {
  // Point of x cos θ + y sin θ = ρ at abscissa t along the line.
  const double x = l.rho * std::cos(l.theta) - t * std::sin(l.theta), y = l.rho * std::sin(l.theta) + t * std::cos(l.theta);
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, x, y, ip);
  return ip;
}

/// Distance in pixels from a pixel to the line (normalised ρ, θ).
double pixelDistance(const vpCameraParameters &cam, const ImageLine &l, const vpImagePoint &p) {
  const double c = std::cos(l.theta) / cam.get_px(), s = std::sin(l.theta) / cam.get_py();
  const double f = c * (p.get_u() - cam.get_u0()) + s * (p.get_v() - cam.get_v0()) - l.rho;
  return std::fabs(f) / std::hypot(c, s);
}

class LinesTracker : public PrimitiveTracker {
 public:
  LinesTracker(size_t count, const TrackerSpec &settings, const vpCameraParameters &cam)
      : count_(count), settings_(settings), cam_(cam) {
    configureMe(me_, settings, settings.sample_step);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    if (seed.lines.size() != count_)
      throw TrackingLost("expected " + std::to_string(count_) + " seed lines, got " + std::to_string(seed.lines.size()));
    lines_.clear();
    for (size_t k = 0; k < count_; ++k) {
      lines_.push_back(newLine());
      // A seed from the geometry is exact; one from a person or a detection may be a few pixels off.
      start(I, k, seed.lines[k][0], seed.lines[k][1], "initialisation failed", seed.exact ? 1 : me_.getRange());
    }
    measure(I);
  }

  void track(const vpImage<unsigned char> &I, const TrackGuide &guide) override {
    const ImageMeasurement before = measurement_;
    for (size_t k = 0; k < lines_.size(); ++k) {
      const ImageLine predicted =
          guide.predicted && guide.predicted->lines.size() == count_ ? guide.predicted->lines[k] : before.lines[k];
      vpImagePoint a, b;
      lines_[k]->getExtremities(a, b);
      auto segment = projectOnLine(cam_, predicted, a, b);
      if (!clipToImage(segment[0], segment[1], I.getWidth(), I.getHeight(), kBorderMargin) ||
          vpImagePoint::distance(segment[0], segment[1]) < kMinVisibleLinePx)
        throw TrackingLost("line " + std::to_string(k) + ": out of view");
      const bool moved = std::max(pixelDistance(cam_, before.lines[k], segment[0]),
                                  pixelDistance(cam_, before.lines[k], segment[1])) > kReplacePx;
      try {
        RangeFor range(me_, guide.range);
        if (moved) moveSites(*lines_[k], before.lines[k], predicted);
        lines_[k]->track(I);
        if (lines_[k]->numberOfSignal() < kMinSites) throw TrackingLost("too few sites");
      } catch (const std::exception &) {
        // Once more from the prediction, wider: the motion was larger than the filter thought.
        RangeFor range(me_, guide.retry_range);
        start(I, k, segment[0], segment[1], "lost", guide.retry_range);
      }
      visible_px_.resize(count_);
      visible_px_[k] = vpImagePoint::distance(segment[0], segment[1]);
    }
    measure(I);
    judge();
  }

  ImageMeasurement measurement() const override { return measurement_; }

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
    // (i, j) = (v, u) swaps the axes: an angle turns the other way there.
    const double turn = std::fabs(tilt) < M_PI / 2 ? -tilt : -wrapAngle(tilt - M_PI);
    for (auto &site : line.getMeList()) {
      vpImagePoint p(site.ifloat, site.jfloat);
      const auto moved = projectOnLine(cam_, to, p, p);
      site.ifloat = moved[0].get_i();
      site.jfloat = moved[0].get_j();
      site.i = static_cast<int>(std::lround(site.ifloat));
      site.j = static_cast<int>(std::lround(site.jfloat));
      if (std::fabs(turn) > vpMath::rad(1.0)) site.alpha += turn;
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
  void judge() const {
    for (size_t k = 0; k < lines_.size(); ++k) {
      const double expected = visible_px_[k] / settings_.sample_step;
      const unsigned sites = lines_[k]->numberOfSignal();
      if (sites < std::max<double>(kMinSites, settings_.min_site_fraction * expected))
        throw TrackingLost("line " + std::to_string(k) + ": only " + std::to_string(sites) + " moving-edge sites on the " +
                           std::to_string(static_cast<int>(visible_px_[k])) + " px in view (expected about " +
                           std::to_string(static_cast<int>(expected)) + ")");
      if (residuals_[k] > settings_.max_residual_px)
        throw TrackingLost("line " + std::to_string(k) + ": the edge does not fit a line (median residual " +
                           std::to_string(residuals_[k]) + " px)");
    }
  }

  /// ViSP's line, then its sites refined to sub-pixel and the line fitted again.
  void measure(const vpImage<unsigned char> &I) {
    measurement_.lines.clear();
    residuals_.clear();
    for (const auto &line : lines_) {
      vpFeatureLine feature;
      vpFeatureBuilder::create(feature, cam_, *line);
      const ImageLine tracked{feature.getRho(), feature.getTheta()};
      // The line's unit normal in pixels: (cos θ / px, sin θ / py), normalised.
      double nu = std::cos(tracked.theta) / cam_.get_px(), nv = std::sin(tracked.theta) / cam_.get_py();
      const double norm = std::hypot(nu, nv);
      nu /= norm;
      nv /= norm;
      std::vector<vpImagePoint> edges;
      for (const auto &site : goodSites(line->getMeList()))
        if (auto refined = refineEdgePoint(I, site, nu, nv)) edges.push_back(*refined);
      const auto fitted = fitLine(edges, cam_, tracked);
      const ImageLine result = fitted ? *fitted : tracked;
      std::vector<double> distances;
      for (const auto &p : edges) distances.push_back(pixelDistance(cam_, result, p));
      residuals_.push_back(median(distances));
      measurement_.lines.push_back(result);
    }
  }

  size_t count_;
  TrackerSpec settings_;
  vpCameraParameters cam_;
  vpMe me_;
  ImageMeasurement measurement_;
  std::vector<std::unique_ptr<vpMeLine>> lines_;
  std::vector<double> visible_px_, residuals_;
};

}  // namespace

std::array<vpImagePoint, 2> projectOnLine(const vpCameraParameters &cam, const ImageLine &line, const vpImagePoint &a,
                                          const vpImagePoint &b) {
  // The line in pixels: c u + s v = d with (c, s) = (cos θ / px, sin θ / py).
  const double c = std::cos(line.theta) / cam.get_px(), s = std::sin(line.theta) / cam.get_py();
  const double d = line.rho + c * cam.get_u0() + s * cam.get_v0();
  const double n2 = c * c + s * s;
  std::array<vpImagePoint, 2> out;
  const vpImagePoint *ends[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    const double f = (c * ends[i]->get_u() + s * ends[i]->get_v() - d) / n2;
    out[i].set_uv(ends[i]->get_u() - f * c, ends[i]->get_v() - f * s);
  }
  return out;
}

std::unique_ptr<PrimitiveTracker> makeLinesTracker(size_t count, const TrackerSpec &settings,
                                                   const vpCameraParameters &cam) {
  return std::make_unique<LinesTracker>(count, settings, cam);
}

}  // namespace primservo
