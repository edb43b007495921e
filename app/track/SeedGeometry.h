#pragma once
// What the seeds from the geometry (PrimitiveKind::seedFromGeometry) share:
// points of the object frame in the camera frame, and seed segments between
// two 3D points, clipped to the image and shrunk away from their ends.

#include <array>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>

#include "Scene.h"

namespace primservo {

/// The object-frame point p in the camera frame (3 coordinates).
vpColVector cameraPoint(const vpHomogeneousMatrix &cMo, const Vec3 &p);

/// A seed segment from two 3D points (camera frame), shrunk and clipped.
/// Throws TrackingLost naming `what_line` when it is behind the camera, out of the image or too short.
std::array<vpImagePoint, 2> seedSegment(const vpCameraParameters &cam, const vpColVector &A, const vpColVector &B,
                                        unsigned width, unsigned height, const std::string &what_line);

}  // namespace primservo
