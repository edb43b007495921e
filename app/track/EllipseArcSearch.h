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

/// Which side of the contour is the brighter: +1 the inside (a white dot), −1
/// the outside, 0 not known. An edge of the other sign is not this contour.
using Polarity = int;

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
                                            int reach, double margin, Polarity polarity = 0);

/// The polarity of an ellipse in an image: the sign of the median grey-level
/// step from 3 px outside to 3 px inside along the samples' normals (0 when
/// the steps disagree or are under 10 grey levels).
Polarity contourPolarity(const vpImage<unsigned char> &I, const std::vector<ArcSample> &samples);

/// Searches every sample along its normal; samples closer than `margin` px to
/// the image border are skipped (the masks would read outside the image).
/// ViSP's search ignores the edge's sign: with a known `polarity` an edge of
/// the other sign (the far side of a small dot, the border of what it lies on)
/// is not taken.
ArcEdges searchArc(const vpImage<unsigned char> &I, const vpMe &me, const std::vector<ArcSample> &samples,
                   double margin, Polarity polarity = 0);

}  // namespace primservo
