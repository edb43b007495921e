// The trackers' common parts and where they start: ViSP's vpMe settings,
// sites, the tracker of each primitive, and the seeds (from the geometry in
// simulate, from a quadrilateral's corners).

#include "Tracking.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpSphere.h>

#include "ImageGeometry.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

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

}  // namespace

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

double median(std::vector<double> values) { return medianInPlace(values); }

double medianInPlace(std::vector<double> &values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

std::unique_ptr<PrimitiveTracker> makeTracker(const Primitive &primitive, const TrackerSpec &settings,
                                              const vpCameraParameters &cam) {
  if (std::holds_alternative<CylinderPrimitive>(primitive)) return makeLinesTracker(2, settings, cam);
  if (std::holds_alternative<SquarePrimitive>(primitive)) return makeLinesTracker(4, settings, cam);
  if (std::holds_alternative<LinePrimitive>(primitive)) return makeLinesTracker(1, settings, cam);
  if (std::holds_alternative<SpherePrimitive>(primitive) || std::holds_alternative<EllipsePrimitive>(primitive))
    return makeEllipseTracker(settings, cam);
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
  seed.exact = true;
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
    // A long segment of the line, both ends in front of the camera (at least half the point's depth).
    const vpColVector p = transform(cMo, l->point);
    const vpRotationMatrix R = cMo.getRotationMatrix();
    const double dz = R[2][0] * l->direction[0] + R[2][1] * l->direction[1] + R[2][2] * l->direction[2];
    double reach = 10.0;
    if (p[2] > 0 && std::fabs(dz) > 1e-12) reach = std::min(reach, 0.5 * p[2] / std::fabs(dz));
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
