// The trackers' common parts and where they start: ViSP's vpMe settings,
// sites, the tracker of each primitive and its seed from the geometry (both
// through its PrimitiveKind), seed segments, a quadrilateral's corners.

#include "Tracking.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include "ImageGeometry.h"
#include "PrimitiveKind.h"
#include "SeedGeometry.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

vpImagePoint toPixel(const vpCameraParameters &cam, const vpColVector &cP) {
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, cP[0] / cP[2], cP[1] / cP[2], ip);
  return ip;
}

}  // namespace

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

vpColVector cameraPoint(const vpHomogeneousMatrix &cMo, const Vec3 &p) {
  vpColVector o(4, 1.0);
  for (int i = 0; i < 3; ++i) o[i] = p[i];
  vpColVector c = cMo * o;
  c.resize(3, false);
  return c;
}


void configureMe(vpMe &me, const TrackerSpec &s, double sample_step) {
  me.setRange(static_cast<unsigned>(s.range));
  me.setThreshold(s.threshold);
  me.setSampleStep(sample_step);
  me.setMaskSize(static_cast<unsigned>(s.mask_size));
  me.setMaskNumber(180);
}

void drawSites(vpImage<vpRGBa> &I, const std::list<vpMeSite> &sites) {
  for (const auto &site : sites) {
    const vpColor color = site.getState() == vpMeSite::NO_SUPPRESSION ? vpColor::green : vpColor::red;
    vpImageDraw::drawCross(I, vpImagePoint(site.get_ifloat(), site.get_jfloat()), 3, color);
  }
}

int maskAngleDeg(double alpha) {
  double tangent = alpha + M_PI / 2;
  while (tangent < 0) tangent += M_PI;
  while (tangent > M_PI) tangent -= M_PI;
  const int degrees = static_cast<int>(std::lround(vpMath::deg(tangent)));
  return degrees == 180 ? 0 : degrees;
}

void turnSiteNormal(vpMeSite &site, double turn) {
  const int before = maskAngleDeg(site.alpha);
  site.alpha += turn;
  if (std::abs(maskAngleDeg(site.alpha) - before) > 90) site.mask_sign = -site.mask_sign;
}

double median(std::vector<double> values) { return medianInPlace(values); }

double medianInPlace(std::vector<double> &values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

std::unique_ptr<PrimitiveTracker> makeTracker(const Primitive &primitive, const TrackerSpec &settings,
                                              const vpCameraParameters &cam) {
  return kindOf(primitive).tracker(settings, cam);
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
  TrackerSeed seed = kindOf(primitive).seedFromGeometry(primitive, cMo, cam, width, height);
  seed.ordered = true;
  seed.exact = true;
  return seed;
}

}  // namespace primservo
