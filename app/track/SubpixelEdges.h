#pragma once
// Sub-pixel refinement of ViSP's moving-edge sites. vpMeSite (3.5.0) places
// each site on a whole pixel along its normal, which biases a fitted line by
// up to half a pixel when the edge is nearly aligned with the pixel grid. Each
// site is moved to where the intensity profile along its normal crosses the
// mean of the two levels on either side of the edge (each a line fitted just
// beyond the edge's ramp, so that shading and motion blur do not pull it),
// then the primitive is fitted again: total least squares for a line, an
// algebraic ellipse fit for an ellipse.

#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "ImageMeasurement.h"

namespace primservo {

/// How the refinement reads the profile where it leaves the image.
enum class BeyondBorder {
  refuse,     ///< no edge point (the profile must be wholly inside)
  replicate,  ///< the border pixels continue outside: an edge a few pixels from the border is still found
};

/// Where the levels on either side of a blurred edge (its ramp wider than a
/// sharp edge's two or three samples) are fitted.
enum class BlurredLevels {
  /// Beyond the ramp's shorter half about the edge, the edge then placed by
  /// the area under the profile: a blurred step with a shaded side (a limb)
  /// within 0.3 px. For lines: on the hand-held sequences the worst line
  /// frames fall from 9 px to under 1 px.
  beyond_half_ramp,
  /// 2-4 px from the gradient peak, as for a sharp edge. For ellipses: a small
  /// sphere's inside is shaded steeply and curved, and levels fitted beyond
  /// its ramp moved `make bench`'s worst sphere frame from 0.16 to 0.29 px
  /// (μ 0.46 % to 1.47 %) for no gain on the shipped hand-held sphere.
  as_sharp,
};

/// Intensities at centre + (k − M)·(nu, nv) into samples[k], k = M − half …
/// M + half (bilinear); false when one leaves the image (`refuse`).
bool readNormalProfile(const vpImage<unsigned char> &I, const vpImagePoint &centre, double nu, double nv, int M,
                       int half, BeyondBorder beyond, double *samples);

/// The edge point nearest `site` along the unit normal (nu, nv), in pixels;
/// nothing when no clear gradient peak lies within `reach` pixels.
std::optional<vpImagePoint> refineEdgePoint(const vpImage<unsigned char> &I, const vpImagePoint &site, double nu,
                                            double nv, int reach = 3, BeyondBorder beyond = BeyondBorder::refuse,
                                            BlurredLevels levels = BlurredLevels::beyond_half_ramp);

/// Line x cos θ + y sin θ = ρ (normalised) through edge points given in
/// pixels, by total least squares: points beyond 3 robust sigmas dropped
/// until the kept set stays, then an end point judged against the others'
/// fit (an end on a corner or on texture, which tilts the fit towards itself
/// and so hides in the scatter it makes). The representation closest to
/// `reference` is returned. Nothing with < 3 points.
std::optional<ImageLine> fitLine(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                 const ImageLine &reference);

/// How fitEllipse solves its algebraic least squares: OpenCV's cv::fitEllipse
/// (SVD of the N×5 system, in float), or the same equations' 5×5 normal
/// equations in double (cheaper; fine on a whole contour).
enum class EllipseSolver { opencv, normal_equations };

/// Ellipse (centre and n_ij, normalised) through edge points given in pixels.
std::optional<ImageEllipse> fitEllipse(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                       EllipseSolver solver = EllipseSolver::opencv);

}  // namespace primservo
