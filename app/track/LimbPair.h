#pragma once
// Whether two detected straight edges can be the two limbs of one cylinder.
// Near-parallel lines are common in real scenes (a table's edges, a door's
// frame, a bar's sides); a cylinder's limbs also face each other along their
// length and have the cylinder on the same side of both, between them: its
// inside is darker (or brighter) than what lies outside each limb.

#include <visp3/core/vpImage.h>

#include "AutoDetect.h"

namespace primservo {

/// How far a cylinder's two limbs may converge in the image (perspective):
/// detection requires it of a pair, and a limb placed rather than seen must
/// be found within it of the other.
constexpr double kMaxLimbAngleDeg = 10.0;

/// The part of each segment that faces the other (projected on it), over the
/// shorter one's length: 1 when one lies wholly beside the other, 0 when they
/// do not face each other at all.
double facingFraction(const DetectedLine &l1, const DetectedLine &l2);

/// Whether what lies between the two edges differs from what lies outside
/// each of them the same way (darker inside both, or brighter inside both),
/// by at least `min_contrast` grey levels on average: the two sides of one
/// object. Read on `I` a few pixels either side of each edge where the two
/// face each other.
bool sameInsideContrast(const vpImage<unsigned char> &I, const DetectedLine &l1, const DetectedLine &l2,
                        double min_contrast);

/// Whether the pixel (u, v) lies between the two edges, where they face each
/// other: a point a person picks on the cylinder itself.
bool liesBetween(const DetectedLine &l1, const DetectedLine &l2, double u, double v);

}  // namespace primservo
