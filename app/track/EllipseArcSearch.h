#pragma once
// Moving edges on an arc of an ellipse too short for vpMeEllipse: in 3.5.0
// vpMeEllipse::track refuses an arc spanning under 120° of its parameter,
// which is all that a large ellipse cut by the image border may show. Each
// sample of the predicted arc becomes one of ViSP's vpMeSite, searched along
// the ellipse's normal with the tracker's vpMe (range, threshold, masks), and
// its edge is refined to sub-pixel as for the whole ellipse.

#include <list>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeSite.h>

namespace primservo {

/// A point of the predicted ellipse and its unit normal (u, v).
struct ArcSample {
  vpImagePoint point;
  double nu = 0, nv = 0;
};

struct ArcEdges {
  std::list<vpMeSite> sites;        ///< the sites that found an edge (for the overlay)
  std::vector<vpImagePoint> edges;  ///< their sub-pixel edge points
};

/// The edge nearest each sample along its normal, within `reach` px, refined
/// to sub-pixel with the border replicated: edges down to `margin` px from the
/// border are kept, which ViSP's moving edges (whose masks stay 4 px inside)
/// cannot see. For a fit on a cut arc, where the arc along the border is what
/// fixes the centre.
std::vector<vpImagePoint> edgesAlongNormals(const vpImage<unsigned char> &I, const std::vector<ArcSample> &samples,
                                            int reach, double margin);

/// Searches every sample along its normal; samples closer than `margin` px to
/// the image border are skipped (the masks would read outside the image).
ArcEdges searchArc(const vpImage<unsigned char> &I, const vpMe &me, const std::vector<ArcSample> &samples,
                   double margin);

}  // namespace primservo
