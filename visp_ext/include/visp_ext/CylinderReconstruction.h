#pragma once
/*!
  \file CylinderReconstruction.h
  \brief Cylinder axis in the camera frame from its two image lines and its known radius.

  Line i, x cos(theta_i) + y sin(theta_i) = rho_i, and the optical centre span
  the plane n_i . P = 0 with n_i ∝ (cos(theta_i), sin(theta_i), -rho_i), tangent
  to the cylinder. The axis direction is n1 x n2, and the axis lies at
  distance r from both planes, on their cylinder side: m_i . P0 = r with
  m_i = sigma_i n_i / |n_i|, sigma_i = +-1, and P0 . d = 0 for the nearest
  point, so P0 = r (m2 x d + d x m1) / (m1 . (m2 x d)).
  The sides sigma_i come from a point known to be in the cylinder's image
  (sigma_i = sign of n_i . (x, y, 1)); without one, the cylinder is taken
  between the lines in the narrower of the two angular sectors
  (sigma1 sigma2 n1 . n2 < 0, i.e. it subtends less than 90 degrees seen from
  the optical centre, which holds beyond sqrt(2) r from the axis) and in front
  of the camera (z0 > 0). Lines in the convention of paper eq. (15) (normal
  towards the cylinder's image, as alignLimbsToDesired() gives) have sigma_i = +1.
*/

#include <visp3/core/vpColVector.h>

namespace primservo
{

/*! A cylinder axis in the camera frame: unit direction (a, b, c) and nearest point (x0, y0, z0) to the optical centre. */
struct CylinderAxis {
  vpColVector direction = vpColVector(3, 0.0);
  vpColVector point = vpColVector(3, 0.0);
};

/*!
  \param[in] rho1, theta1, rho2, theta2 : the two image lines (normalised coordinates), any order and sign.
  \param[in] r : radius (m).
  \param[in] x_inside, y_inside : a normalised image point inside the cylinder's image, between the lines.
  \throw vpException::badValue when the lines are the same, or the point is on a line.
*/
CylinderAxis reconstructCylinderAxis(double rho1, double theta1, double rho2, double theta2, double r, double x_inside,
                                     double y_inside);

/*! Same without a point: narrower sector, in front of the camera (see the file comment). */
CylinderAxis reconstructCylinderAxis(double rho1, double theta1, double rho2, double theta2, double r);

} // namespace primservo
