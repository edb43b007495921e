#include "Tracking.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpSphere.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeEllipse.h>
#include <visp3/me/vpMeLine.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureLine.h>

#include "ImageGeometry.h"
#include "SubpixelEdges.h"

namespace primservo {
namespace {

constexpr double kBorderMargin = 8.0;      // pixels kept free along the image border for the masks
constexpr double kSegmentShrink = 0.12;    // fraction dropped at both ends of a seed segment
constexpr double kMinSiteFraction = 0.25;  // of the sites a tracker started with
constexpr unsigned kMinSites = 6;
constexpr double kRestartCentrePx = 0.3;        // ellipse: restart ViSP's tracker beyond this centre gap
constexpr double kRestartSizeFraction = 0.01;   // or this relative gap in n20 + n02
constexpr double kResampleFraction = 0.8;       // ellipse: resample when fewer sites than this fraction are left

void configureMe(vpMe &me, const TrackerSpec &s, double sample_step) {
  me.setRange(static_cast<unsigned>(s.range));
  me.setThreshold(s.threshold);
  me.setSampleStep(sample_step);
  me.setMaskSize(static_cast<unsigned>(s.mask_size));
  me.setMaskNumber(180);
}

std::string what(const vpException &e) { return e.getStringMessage(); }

vpImagePoint toPixel(const vpCameraParameters &cam, const vpColVector &cP) {
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, cP[0] / cP[2], cP[1] / cP[2], ip);
  return ip;
}

/// A seed segment from two 3D points (camera frame), shrunk and clipped.
std::array<vpImagePoint, 2> seedSegment(const vpCameraParameters &cam, const vpColVector &A, const vpColVector &B,
                                        unsigned width, unsigned height, const std::string &what_line) {
  if (A[2] <= 0 || B[2] <= 0) throw TrackingLost(what_line + " is behind the camera");
  vpImagePoint a = toPixel(cam, A), b = toPixel(cam, B);
  if (!clipToImage(a, b, width, height, kBorderMargin)) throw TrackingLost(what_line + " is not in the image");
  const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
  vpImagePoint a2, b2;
  a2.set_uv(a.get_u() + kSegmentShrink * du, a.get_v() + kSegmentShrink * dv);
  b2.set_uv(b.get_u() - kSegmentShrink * du, b.get_v() - kSegmentShrink * dv);
  if (vpImagePoint::distance(a2, b2) < 20) throw TrackingLost(what_line + " is too short in the image");
  return {a2, b2};
}

vpColVector transform(const vpHomogeneousMatrix &cMo, const Vec3 &p) {
  vpColVector o(4, 1.0);
  for (int i = 0; i < 3; ++i) o[i] = p[i];
  vpColVector c = cMo * o;
  c.resize(3, false);
  return c;
}

/// The two generators of a cylinder along which the limbs lie (camera frame):
/// the cross-section circle's points whose tangent plane holds the optical centre.
void cylinderGenerators(const CylinderPrimitive &c, const vpHomogeneousMatrix &cMo, vpColVector ends[2][2]) {
  const vpColVector center = transform(cMo, c.point);
  vpColVector d(3);
  const vpRotationMatrix R = cMo.getRotationMatrix();
  for (int i = 0; i < 3; ++i) d[i] = R[i][0] * c.axis[0] + R[i][1] * c.axis[1] + R[i][2] * c.axis[2];
  const vpColVector P0 = center - vpColVector::dotProd(center, d) * d;  // axis point nearest the optical centre
  const double D = P0.frobeniusNorm();
  const vpColVector u = -P0 / D, w = vpColVector::crossProd(d, u);
  const double cos_phi = c.radius / D, sin_phi = std::sqrt(std::max(0.0, 1 - cos_phi * cos_phi));
  const double t_center = vpColVector::dotProd(center - P0, d);
  for (int k = 0; k < 2; ++k) {
    const vpColVector g = P0 + c.radius * (cos_phi * u + (k == 0 ? 1.0 : -1.0) * sin_phi * w);
    ends[k][0] = g + (t_center - c.length / 2) * d;
    ends[k][1] = g + (t_center + c.length / 2) * d;
  }
}

vpImagePoint linePoint(const vpCameraParameters &cam, double rho, double theta, double t) {
  // Point of x cos θ + y sin θ = ρ at abscissa t along the line.
  const double x = rho * std::cos(theta) - t * std::sin(theta), y = rho * std::sin(theta) + t * std::cos(theta);
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, x, y, ip);
  return ip;
}

std::vector<vpImagePoint> goodSites(const std::list<vpMeSite> &sites) {
  std::vector<vpImagePoint> points;
  for (const auto &site : sites)
    if (site.getState() == vpMeSite::NO_SUPPRESSION) points.emplace_back(site.get_ifloat(), site.get_jfloat());
  return points;
}

void drawSites(vpImage<vpRGBa> &I, const std::list<vpMeSite> &sites) {
  for (const auto &site : sites) {
    const vpColor color = site.getState() == vpMeSite::NO_SUPPRESSION ? vpColor::green : vpColor::red;
    vpImageDraw::drawCross(I, vpImagePoint(site.get_ifloat(), site.get_jfloat()), 3, color);
  }
}

// --- lines -----------------------------------------------------------------
class LinesTracker : public PrimitiveTracker {
 public:
  LinesTracker(size_t count, const TrackerSpec &settings, const vpCameraParameters &cam) : count_(count), cam_(cam) {
    configureMe(me_, settings, settings.sample_step);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    if (seed.lines.size() != count_)
      throw TrackingLost("expected " + std::to_string(count_) + " seed lines, got " + std::to_string(seed.lines.size()));
    lines_.clear();
    initial_sites_.clear();
    for (size_t k = 0; k < count_; ++k) {
      auto line = std::make_unique<vpMeLine>();
      line->setMe(&me_);
      line->setDisplay(vpMeSite::NONE);
      // Both sides of a line may have the same grey level (3.5.0 throws then).
      line->computeRhoSignFromIntensity(false);
      try {
        line->initTracking(I, seed.lines[k][0], seed.lines[k][1]);
      } catch (const vpException &e) {
        throw TrackingLost("line " + std::to_string(k) + ": initialisation failed (" + what(e) + ")");
      }
      initial_sites_.push_back(std::max(kMinSites, line->numberOfSignal()));
      lines_.push_back(std::move(line));
    }
    measure(I);
  }

  void track(const vpImage<unsigned char> &I) override {
    for (size_t k = 0; k < lines_.size(); ++k) {
      try {
        lines_[k]->track(I);
      } catch (const vpException &e) {
        throw TrackingLost("line " + std::to_string(k) + ": " + what(e));
      }
      const unsigned sites = lines_[k]->numberOfSignal();
      if (sites < std::max<double>(kMinSites, kMinSiteFraction * initial_sites_[k]))
        throw TrackingLost("line " + std::to_string(k) + ": only " + std::to_string(sites) + " moving-edge sites left of " +
                           std::to_string(initial_sites_[k]));
    }
    measure(I);
  }

  ImageMeasurement measurement() const override { return measurement_; }

  void draw(vpImage<vpRGBa> &I) const override {
    const auto m = measurement();
    const double reach = 2.0 * (I.getWidth() + I.getHeight()) / cam_.get_px();
    for (size_t k = 0; k < lines_.size(); ++k) {
      vpImagePoint a = linePoint(cam_, m.lines[k].rho, m.lines[k].theta, -reach);
      vpImagePoint b = linePoint(cam_, m.lines[k].rho, m.lines[k].theta, reach);
      if (clipToImage(a, b, I.getWidth(), I.getHeight(), 0)) vpImageDraw::drawLine(I, a, b, vpColor::blue, 1);
      drawSites(I, lines_[k]->getMeList());
    }
  }

 private:
  /// ViSP's line, then its sites refined to sub-pixel and the line fitted again.
  void measure(const vpImage<unsigned char> &I) {
    measurement_.lines.clear();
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
      measurement_.lines.push_back(fitted ? *fitted : tracked);
    }
  }

  size_t count_;
  vpCameraParameters cam_;
  vpMe me_;
  ImageMeasurement measurement_;
  std::vector<std::unique_ptr<vpMeLine>> lines_;
  std::vector<unsigned> initial_sites_;
};

// --- ellipse -----------------------------------------------------------------
class EllipseTracker : public PrimitiveTracker {
 public:
  EllipseTracker(const TrackerSpec &settings, const vpCameraParameters &cam) : cam_(cam) {
    // In 3.5.0 the ellipse's sample step is an angle in degrees.
    configureMe(me_, settings, settings.ellipse_sample_step);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    ellipse_ = std::make_unique<vpMeEllipse>();
    ellipse_->setMe(&me_);
    ellipse_->setDisplay(vpMeSite::NONE);
    try {
      if (seed.ellipse_points.size() >= 5) {
        ellipse_->initTracking(I, seed.ellipse_points);
      } else if (seed.has_ellipse) {
        vpColVector param(5);
        param[0] = seed.ellipse_center.get_u();
        param[1] = seed.ellipse_center.get_v();
        param[2] = seed.n20;
        param[3] = seed.n11;
        param[4] = seed.n02;
        ellipse_->initTracking(I, param);
      } else {
        throw TrackingLost("an ellipse needs five contour points or its moments to start");
      }
    } catch (const vpException &e) {
      throw TrackingLost("ellipse: initialisation failed (" + what(e) + ")");
    }
    initial_sites_ = std::max(kMinSites, ellipse_->numberOfSignal());
    checkInImage(I);
    measure(I);
  }

  void track(const vpImage<unsigned char> &I) override {
    try {
      ellipse_->track(I);
    } catch (const vpException &e) {
      throw TrackingLost("ellipse: " + what(e));
    }
    const unsigned sites = ellipse_->numberOfSignal();
    if (sites < std::max<double>(kMinSites, kMinSiteFraction * initial_sites_))
      throw TrackingLost("ellipse: only " + std::to_string(sites) + " moving-edge sites left of " +
                         std::to_string(initial_sites_));
    checkInImage(I);
    // Restart ViSP's tracker from the refined ellipse, at most once a frame,
    // when it strays from it (vpMeEllipse drifts when its whole-pixel sites
    // bias its own fit: small ellipses slowly shrink onto the shading), or
    // when sites are left on one arc only (a poorly conditioned fit): the
    // whole contour is then sampled again.
    const bool strays = measure(I);
    const bool one_arc = sites < kResampleFraction * initial_sites_;
    if (measurement_.ellipse && (strays || one_arc)) {
      const ImageMeasurement refined = measurement_;
      restartAt(I, *refined.ellipse);
      // A drift is the tracker's problem, not the measurement's: keep it; an
      // arc-only fit is measured again on the resampled contour.
      if (one_arc) measure(I);
      else measurement_ = refined;
    }
  }

  ImageMeasurement measurement() const override { return measurement_; }

 private:
  /// ViSP's ellipse, then its sites refined to sub-pixel and the ellipse fitted
  /// again. Returns whether ViSP's own ellipse strays from the refined one.
  bool measure(const vpImage<unsigned char> &I) {
    const ImageMeasurement tracked = visp();
    measurement_ = tracked;
    const vpImagePoint c = ellipse_->getCenter();
    const vpColVector n = ellipse_->get_nij();
    const double det = n[0] * n[2] - n[1] * n[1];
    if (!(det > 0)) return false;
    std::vector<vpImagePoint> edges;
    for (const auto &site : goodSites(ellipse_->getMeList())) {
      // Normal of the conic (p − c)ᵀ Σ⁻¹ (p − c) = 4 at p: Σ⁻¹ (p − c).
      const double du = site.get_u() - c.get_u(), dv = site.get_v() - c.get_v();
      double nu = (n[2] * du - n[1] * dv) / det, nv = (-n[1] * du + n[0] * dv) / det;
      const double norm = std::hypot(nu, nv);
      if (norm <= 0) continue;
      if (auto refined = refineEdgePoint(I, site, nu / norm, nv / norm)) edges.push_back(*refined);
    }
    const auto fitted = fitEllipse(edges, cam_);
    if (!fitted) return false;
    measurement_.ellipse = *fitted;
    const ImageEllipse &visp_ellipse = *tracked.ellipse;
    const double centre_gap = cam_.get_px() * std::hypot(fitted->xc - visp_ellipse.xc, fitted->yc - visp_ellipse.yc);
    const double size_gap = std::fabs((fitted->n20 + fitted->n02) / (visp_ellipse.n20 + visp_ellipse.n02) - 1);
    return centre_gap > kRestartCentrePx || size_gap > kRestartSizeFraction;
  }

  void restartAt(const vpImage<unsigned char> &I, const ImageEllipse &e) {
    const double px = cam_.get_px(), py = cam_.get_py();
    vpColVector param(5);
    param[0] = cam_.get_u0() + px * e.xc;
    param[1] = cam_.get_v0() + py * e.yc;
    param[2] = e.n20 * px * px;
    param[3] = e.n11 * px * py;
    param[4] = e.n02 * py * py;
    try {
      ellipse_->initTracking(I, param);
    } catch (const vpException &error) {
      throw TrackingLost("ellipse: restart failed (" + what(error) + ")");
    }
  }

  ImageMeasurement visp() const {
    const vpImagePoint c = ellipse_->getCenter();
    const vpColVector n = ellipse_->get_nij();  // pixels²
    const double px = cam_.get_px(), py = cam_.get_py();
    ImageEllipse e;
    e.xc = (c.get_u() - cam_.get_u0()) / px;
    e.yc = (c.get_v() - cam_.get_v0()) / py;
    e.n20 = n[0] / (px * px);
    e.n11 = n[1] / (px * py);
    e.n02 = n[2] / (py * py);
    return {{}, e};
  }

 public:
  void draw(vpImage<vpRGBa> &I) const override {
    const vpColVector n = ellipse_->get_nij();
    drawEllipse(I, ellipse_->getCenter(), n[0], n[1], n[2], vpColor::blue);
    drawSites(I, ellipse_->getMeList());
  }

 private:
  void checkInImage(const vpImage<unsigned char> &I) const {
    const vpImagePoint c = ellipse_->getCenter();
    if (c.get_u() < 0 || c.get_v() < 0 || c.get_u() >= I.getWidth() || c.get_v() >= I.getHeight())
      throw TrackingLost("ellipse: its centre left the image");
  }

  vpCameraParameters cam_;
  vpMe me_;
  ImageMeasurement measurement_;
  std::unique_ptr<vpMeEllipse> ellipse_;
  unsigned initial_sites_ = kMinSites;
};

}  // namespace

std::unique_ptr<PrimitiveTracker> makeTracker(const Primitive &primitive, const TrackerSpec &settings,
                                              const vpCameraParameters &cam) {
  if (std::holds_alternative<CylinderPrimitive>(primitive)) return std::make_unique<LinesTracker>(2, settings, cam);
  if (std::holds_alternative<SquarePrimitive>(primitive)) return std::make_unique<LinesTracker>(4, settings, cam);
  if (std::holds_alternative<LinePrimitive>(primitive)) return std::make_unique<LinesTracker>(1, settings, cam);
  if (std::holds_alternative<SpherePrimitive>(primitive) || std::holds_alternative<EllipsePrimitive>(primitive))
    return std::make_unique<EllipseTracker>(settings, cam);
  throw std::invalid_argument(primitiveTypeName(primitive) + " primitives have no tracker");
}

TrackerSeed seedFromCorners(const std::array<vpImagePoint, 4> &corners) {
  TrackerSeed seed;
  for (int k = 0; k < 4; ++k) {
    const vpImagePoint &a = corners[k], &b = corners[(k + 1) % 4];
    const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
    vpImagePoint a2, b2;
    a2.set_uv(a.get_u() + kSegmentShrink * du, a.get_v() + kSegmentShrink * dv);
    b2.set_uv(b.get_u() - kSegmentShrink * du, b.get_v() - kSegmentShrink * dv);
    seed.lines.push_back({a2, b2});
  }
  return seed;
}

TrackerSeed seedFromGeometry(const Primitive &primitive, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                             unsigned width, unsigned height) {
  TrackerSeed seed;
  seed.ordered = true;
  if (const auto *c = std::get_if<CylinderPrimitive>(&primitive)) {
    vpColVector ends[2][2];
    cylinderGenerators(*c, cMo, ends);
    for (int k = 0; k < 2; ++k)
      seed.lines.push_back(seedSegment(cam, ends[k][0], ends[k][1], width, height, "limb " + std::to_string(k + 1)));
  } else if (const auto *s = std::get_if<SquarePrimitive>(&primitive)) {
    const auto corners = squareCorners(*s);
    for (int k = 0; k < 4; ++k)
      seed.lines.push_back(seedSegment(cam, transform(cMo, corners[k]), transform(cMo, corners[(k + 1) % 4]), width,
                                       height, "edge " + std::to_string(k + 1)));
  } else if (const auto *l = std::get_if<LinePrimitive>(&primitive)) {
    if (!l->geometry) throw std::invalid_argument("a line known only in the image needs init points");
    const double reach = 10.0;
    const Vec3 a{l->point[0] - reach * l->direction[0], l->point[1] - reach * l->direction[1],
                 l->point[2] - reach * l->direction[2]};
    const Vec3 b{l->point[0] + reach * l->direction[0], l->point[1] + reach * l->direction[1],
                 l->point[2] + reach * l->direction[2]};
    seed.lines.push_back(seedSegment(cam, transform(cMo, a), transform(cMo, b), width, height, "line"));
  } else if (const auto *sp = std::get_if<SpherePrimitive>(&primitive)) {
    vpSphere sphere(sp->center[0], sp->center[1], sp->center[2], sp->radius);
    sphere.track(cMo);
    if (sphere.cP[2] <= 0) throw TrackingLost("the sphere is behind the camera");
    const double px = cam.get_px(), py = cam.get_py();
    vpMeterPixelConversion::convertPoint(cam, sphere.get_x(), sphere.get_y(), seed.ellipse_center);
    seed.has_ellipse = true;
    seed.n20 = sphere.get_n20() * px * px;
    seed.n11 = sphere.get_n11() * px * py;
    seed.n02 = sphere.get_n02() * py * py;
    const double u = seed.ellipse_center.get_u(), v = seed.ellipse_center.get_v();
    if (u < 0 || v < 0 || u >= width || v >= height) throw TrackingLost("the sphere is not in the image");
  } else {
    throw std::invalid_argument(primitiveTypeName(primitive) + " primitives cannot be tracked in simulate");
  }
  return seed;
}

}  // namespace primservo
