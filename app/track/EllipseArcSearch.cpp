#include "EllipseArcSearch.h"

#include <algorithm>
#include <cmath>

#include "SubpixelEdges.h"

namespace primservo {

namespace {

constexpr double kPolarityReachPx = 3;   // grey levels compared this far inside and outside the edge
constexpr double kMinPolarityStep = 10;  // grey levels: a weaker step says nothing of the side

/// Grey level at (u, v), nearest pixel; NAN outside the image.
double greyAt(const vpImage<unsigned char> &I, double u, double v) {
  const long j = std::lround(u), i = std::lround(v);
  if (i < 0 || j < 0 || i >= static_cast<long>(I.getHeight()) || j >= static_cast<long>(I.getWidth())) return NAN;
  return I[static_cast<unsigned>(i)][static_cast<unsigned>(j)];
}

/// Inside minus outside across an edge point, along the outward normal (nu, nv).
double stepAcross(const vpImage<unsigned char> &I, const vpImagePoint &p, double nu, double nv) {
  const double r = kPolarityReachPx;
  return greyAt(I, p.get_u() - r * nu, p.get_v() - r * nv) - greyAt(I, p.get_u() + r * nu, p.get_v() + r * nv);
}

}  // namespace

Polarity contourPolarity(const vpImage<unsigned char> &I, const std::vector<ArcSample> &samples) {
  std::vector<double> steps;
  for (const ArcSample &s : samples) {
    const double step = stepAcross(I, s.point, s.nu, s.nv);
    if (std::isfinite(step)) steps.push_back(step);
  }
  if (steps.empty()) return 0;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median = steps[steps.size() / 2];
  return median > kMinPolarityStep ? 1 : median < -kMinPolarityStep ? -1 : 0;
}

ArcEdges searchArc(const vpImage<unsigned char> &I, const vpMe &me, const std::vector<ArcSample> &samples,
                   double margin, Polarity polarity) {
  ArcEdges found;
  const double width = I.getWidth(), height = I.getHeight();
  for (const ArcSample &s : samples) {
    const double u = s.point.get_u(), v = s.point.get_v();
    if (u < margin || v < margin || u > width - 1 - margin || v > height - 1 - margin) continue;
    // vpMeSite's angle, as vpMeEllipse gives it: that of the conic's gradient, in [0, π).
    double alpha = std::atan2(s.nv, s.nu);
    if (alpha < 0) alpha += M_PI;
    vpMeSite site;
    site.init(s.point.get_i(), s.point.get_j(), alpha);
    site.setDisplay(vpMeSite::NONE);
    site.track(I, &me, false);  // the strongest edge within the range: no contrast memory on a new arc
    if (site.getState() != vpMeSite::NO_SUPPRESSION) continue;
    vpImagePoint at;
    at.set_ij(site.ifloat, site.jfloat);
    if (auto edge = refineEdgePoint(I, at, s.nu, s.nv, 3, BeyondBorder::refuse, BlurredLevels::as_sharp)) {
      if (polarity != 0 && !(polarity * stepAcross(I, *edge, s.nu, s.nv) > 0)) continue;  // the other sign: not this contour
      found.sites.push_back(site);
      found.edges.push_back(*edge);
    }
  }
  return found;
}

std::vector<vpImagePoint> edgesAlongNormals(const vpImage<unsigned char> &I, const std::vector<ArcSample> &samples,
                                            int reach, double margin, Polarity polarity) {
  std::vector<vpImagePoint> edges;
  const double width = I.getWidth(), height = I.getHeight();
  auto inside = [&](const vpImagePoint &p, double m) {
    return p.get_u() >= m && p.get_v() >= m && p.get_u() <= width - 1 - m && p.get_v() <= height - 1 - m;
  };
  for (const ArcSample &s : samples) {
    if (!inside(s.point, -reach)) continue;  // its whole search is outside the image
    const auto edge = refineEdgePoint(I, s.point, s.nu, s.nv, reach, BeyondBorder::replicate, BlurredLevels::as_sharp);
    if (!edge || !inside(*edge, margin)) continue;
    if (polarity != 0 && !(polarity * stepAcross(I, *edge, s.nu, s.nv) > 0)) continue;
    edges.push_back(*edge);
  }
  return edges;
}

}  // namespace primservo
