#pragma once
/*!
  \file CylinderFeatures.h
  \brief The cylinder's limb features (rho1, theta1, rho2, theta2), paper eq. (5)-(7) and (15).

  A cylinder (paper eq. (5)) of radius r, unit direction (a, b, c) and nearest
  axis point (x0, y0, z0) to the optical centre (camera frame) projects onto two
  lines D1, D2 (eq. (6)). Both limbs lie in the polar plane of the optical
  centre, x0 X + y0 Y + z0 Z = A^2 with A^2 = x0^2 + y0^2 + z0^2 - r^2; with that
  plane vpFeatureLine::interaction() is the paper's eq. (7):
  lambda_rho = -(x0 rho c + y0 rho s + z0)/A^2, lambda_theta = (y0 c - x0 s)/A^2.

  Convention: the desired value of paper section 4.1 is s_d = (rho_d, 0, rho_d, pi)
  with rho_d = -r / sqrt(zd^2 - r^2) (eq. (15)), i.e. each limb's normal
  (cos theta, sin theta) points into the cylinder's image, where
  x cos(theta) + y sin(theta) - rho > 0. vpCylinder (3.5.0) follows the same
  convention up to 2 pi on theta and the order of the limbs, which depends on
  the sign of the axis direction. Tracked lines come in any order and sign:
  align them with alignLimbsToDesired().
*/

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/visual_features/vpFeatureLine.h>

namespace primservo
{

/*! The two image lines of a cylinder, x cos(theta_i) + y sin(theta_i) = rho_i. */
struct CylinderLimbs {
  double rho1 = 0.0;
  double theta1 = 0.0;
  double rho2 = 0.0;
  double theta2 = 0.0;
};

/*!
  Limbs from the paper's explicit formulas, eq. (6), written in the line
  convention x cos(theta) + y sin(theta) = rho of eq. (15). As printed, eq. (6)
  has two slips: the numerator of c2 reads r y0/A + beta for r x0/A + alpha,
  and its rho_i have the sign of the convention x cos(theta) + y sin(theta) + rho = 0
  (with it eq. (15) would give +r/sqrt(zd^2 - r^2) at theta1 = 0). Here
  rho_i = -(r z0/A -+ gamma)/N_i, which is what eq. (15) and (16) use.

  \param[in] a, b, c : unit axis direction, camera frame.
  \param[in] x0, y0, z0 : a point of the axis, camera frame; its component along
  (a, b, c) is removed first, so any axis point will do.
  \param[in] r : radius (m).
  \throw vpException::fatalError when the optical centre is inside the cylinder.
*/
CylinderLimbs cylinderLimbsFromPaper(double a, double b, double c, double x0, double y0, double z0, double r);

/*! Same from a vpCylinder whose camera-frame parameters cP are up to date (changeFrame() called). */
CylinderLimbs cylinderLimbsFromPaper(const vpCylinder &cylinder);

/*! The desired limbs of paper eq. (15): (rho_d, 0, rho_d, pi), rho_d = -r/sqrt(zd^2 - r^2). */
CylinderLimbs desiredCylinderLimbs(double r, double zd);

/*!
  Sets the plane of a limb feature to the cylinder's polar plane
  x0 X + y0 Y + z0 Z - A^2 = 0 (A^2 = |x0|^2 - r^2), so that
  vpFeatureLine::interaction() is paper eq. (7). (rho, theta) are left as they are.
  \param[in] x0, y0, z0 : nearest axis point to the optical centre, camera frame.
  \param[in] r : radius.
*/
void setLimbPlane(vpFeatureLine &limb, double x0, double y0, double z0, double r);

/*!
  The two limb features of a cylinder whose cP and p are up to date
  (changeFrame() and projection() called), with the plane of setLimbPlane().
  Uses vpFeatureBuilder::create(vpFeatureLine&, const vpCylinder&, int), which
  in 3.5.0 sets that plane (up to a common sign) and vpCylinder's (rho_i, theta_i).
*/
void buildCylinderLimbs(const vpCylinder &cylinder, vpFeatureLine &limb1, vpFeatureLine &limb2);

/*! Same at pose cMo (the cylinder is copied, projected at cMo). */
void buildCylinderLimbs(const vpCylinder &cylinder, const vpHomogeneousMatrix &cMo, vpFeatureLine &limb1,
                        vpFeatureLine &limb2);

/*!
  Matches a pair of limbs to the desired pair: tries both assignments, each
  limb aligned to its desired line with alignLineToReference(), and keeps the
  one with the smaller squared error sum (rho - rho_d)^2 + (theta - theta_d)^2.
  \return true if limb 1 and limb 2 were exchanged.
*/
bool alignLimbsToDesired(CylinderLimbs &limbs, const CylinderLimbs &desired);

/*! Same on features; an exchange swaps the whole features (planes included). */
bool alignLimbsToDesired(vpFeatureLine &limb1, vpFeatureLine &limb2, const vpFeatureLine &desired1,
                         const vpFeatureLine &desired2);

} // namespace primservo
