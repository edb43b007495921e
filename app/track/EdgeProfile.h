#pragma once
// Where an edge lies on a profile of intensities read along its normal: the
// one-dimensional step of the sub-pixel refinement (SubpixelEdges.h), also
// used to centre a line's edge template (LineProfiles.h). The edge is where
// the profile crosses the mean of the two levels on either side (each a line
// fitted just beyond the edge's ramp, so that shading and motion blur do not
// pull it); a blurred edge with a shaded side is then placed by the area under
// the profile, which a blur keeps.

#include <functional>
#include <optional>

namespace primservo {

/// Samples on each side of the centre a profile needs for an edge within
/// `reach` of it: room for the level fits beyond the widest ramp.
int profileHalfLength(int reach);
/// Samples on each side a sharp edge within `reach` needs (the first read).
int profileCoreLength(int reach);

/// The edge's offset (samples) from the centre of `samples`, whose sample k
/// lies at t = k − half, half = profileHalfLength(reach); nothing when no
/// clear gradient peak lies within `reach`. Only samples half − core … half +
/// core must be valid at first (core = profileCoreLength(reach)); a wide ramp
/// calls `read_wide()` for the others (false: they cannot be read, and the
/// sharp edge's levels are used). `blurred_levels`: a wide ramp may have its
/// levels fitted beyond it (else as for a sharp edge).
std::optional<double> edgeInProfile(double *samples, int reach, bool blurred_levels,
                                    const std::function<bool()> &read_wide);

}  // namespace primservo
