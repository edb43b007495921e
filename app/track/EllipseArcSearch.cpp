#include "EllipseArcSearch.h"

#include <cmath>

#include "SubpixelEdges.h"

namespace primservo {

ArcEdges searchArc(const vpImage<unsigned char> &I, const vpMe &me, const std::vector<ArcSample> &samples,
                   double margin) {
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
      found.sites.push_back(site);
      found.edges.push_back(*edge);
    }
  }
  return found;
}

std::vector<vpImagePoint> edgesAlongNormals(const vpImage<unsigned char> &I, const std::vector<ArcSample> &samples,
                                            int reach, double margin) {
  std::vector<vpImagePoint> edges;
  const double width = I.getWidth(), height = I.getHeight();
  auto inside = [&](const vpImagePoint &p, double m) {
    return p.get_u() >= m && p.get_v() >= m && p.get_u() <= width - 1 - m && p.get_v() <= height - 1 - m;
  };
  for (const ArcSample &s : samples) {
    if (!inside(s.point, -reach)) continue;  // its whole search is outside the image
    const auto edge = refineEdgePoint(I, s.point, s.nu, s.nv, reach, BeyondBorder::replicate, BlurredLevels::as_sharp);
    if (edge && inside(*edge, margin)) edges.push_back(*edge);
  }
  return edges;
}

}  // namespace primservo
