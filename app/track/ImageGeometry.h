#pragma once
// Small pixel-space helpers shared by the trackers, the detector and the
// drawings: clipping a segment to the image, and drawing an ellipse given by
// its moments.

#include <visp3/core/vpColor.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>

namespace primservo {

/// Clips the segment a–b to the image [margin, width−1−margin] × [margin,
/// height−1−margin] (Liang–Barsky); false when nothing of it is inside.
bool clipToImage(vpImagePoint &a, vpImagePoint &b, double width, double height, double margin);

/// Draws the ellipse (p − c)ᵀ Σ⁻¹ (p − c) = 4 of the moments Σ = [[n20, n11],
/// [n11, n02]] (pixels²), i.e. the boundary of a filled ellipse with those moments.
void drawEllipse(vpImage<vpRGBa> &I, const vpImagePoint &center, double n20, double n11, double n02,
                 const vpColor &color, unsigned thickness = 1);

}  // namespace primservo
