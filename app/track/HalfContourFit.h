#pragma once
// An ellipse seen over part of its contour only (an occluder across it) is
// fitted on the edges of that part. The fit is then free where no edge lies:
// it bends to reach one stray edge there and passes within a pixel of it,
// so no rule that judges edges by their distance to the fit drops it. Held
// over half of mire-2's disc, a dark bar's corner gave one such edge frame
// after frame: the centre went 2-3 px off, then 16 and 45 px, logged tracked.
// Such an edge is judged by the fit made without it.

#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "ImageMeasurement.h"

namespace primservo {

/// When `edges` leave more than a quarter of `fit`'s contour without an edge
/// (kOpenGapDeg), drops, one after the other (at most kMaxLevers times), the
/// edge, or the edge and its neighbours along the contour (within three
/// sample steps, `sample_step_deg` apart), that lies farthest from the
/// ellipse fitted without it: beyond 3 robust sigmas of that fit and
/// `floor_px`. Returns the ellipse fitted on what is left when anything was
/// dropped, nothing otherwise (`edges` then unchanged). An edge alone in the
/// gap is not dropped for being alone: on mire-2's disc under a bar over a
/// quarter of it, such an edge held the fit where it belonged, and dropping
/// it lost the disc.
std::optional<ImageEllipse> withoutUnsupportedEdges(std::vector<vpImagePoint> &edges, const ImageEllipse &fit,
                                                    const vpCameraParameters &cam, double sample_step_deg,
                                                    double floor_px);

}  // namespace primservo
