#pragma once
/*!
  \file SphereReconstruction.h
  \brief Sphere centre in the camera frame from its image ellipse and its known radius.

  The image ellipse is the section by z = 1 of the cone of apex the optical
  centre tangent to the sphere. With the normalised centre c and ViSP's moments
  Sigma = [[n20, n11], [n11, n02]] (n_ij = mu_ij/area), the ellipse is
  (p - c)^T Q (p - c) = 1 with Q = Sigma^-1 / 4, i.e. P^T M P = 0 for P = (x, y, 1):
  M = [[Q, -Q c], [-c^T Q, c^T Q c - 1]].
  The cone is M ∝ cos^2(alpha) I - u u^T with u the unit direction of the
  centre and alpha the half-angle: the one negative eigenvalue of M has
  eigenvector u, the ratio of the eigenvalues is -tan^2(alpha), and the centre
  is (r / sin(alpha)) u with u_z > 0. Exact, at any pose.
*/

#include <visp3/core/vpColVector.h>

namespace primservo
{

class SphereFeature;

/*!
  \param[in] xc, yc : ellipse centre, normalised coordinates.
  \param[in] n20, n11, n02 : ellipse moments, ViSP's n_ij = mu_ij/area, normalised coordinates.
  \param[in] r : sphere radius (m).
  \return the sphere centre (X0, Y0, Z0) in the camera frame (dim 3).
  \throw vpException::badValue when the moments are not those of an ellipse or r <= 0.
*/
vpColVector reconstructSphereCentre(double xc, double yc, double n20, double n11, double n02, double r);

/*! Same from a SphereFeature's ellipse (e.g. built from a tracked vpMeEllipse). */
vpColVector reconstructSphereCentre(const SphereFeature &feature, double r);

/*!
  Sets a SphereFeature's depth plane from its own ellipse and the known radius,
  so that interaction() is the CURRENT exact interaction matrix of tracked data.
*/
void setDepthFromRadius(SphereFeature &feature, double r);

} // namespace primservo
