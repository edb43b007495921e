#pragma once
/*!
  \file LineConvention.h
  \brief The (rho, theta) ambiguity of an image line, resolved against a reference.

  A line x cos(theta) + y sin(theta) = rho (normalised coordinates, ViSP's
  convention) is the same line as (-rho, theta + pi) and as (rho, theta + 2 k pi).
  vpFeatureLine::error() only wraps theta, so a tracked line whose
  representation differs from the desired one by (-rho, theta + pi) gives a
  wrong error of size 2|rho| + pi. These functions choose the representation
  closest to a reference so that s - s_d is small.
*/

#include <visp3/visual_features/vpFeatureLine.h>

namespace primservo
{

/*! Angle wrapped to [-pi, pi]. */
double wrapAngle(double angle);

/*!
  Rewrites the line (rho, theta) in the representation closest to the
  reference line (rho_ref, theta_ref): if theta is more than pi/2 away from
  theta_ref (modulo 2 pi) the line is flipped to (-rho, theta + pi); then theta
  is written theta_ref + wrap(theta - theta_ref), so that |theta - theta_ref| <= pi/2.
  At exactly pi/2 the representation whose rho is closer to rho_ref is kept.

  \param[in,out] rho, theta : the line, rewritten in place (same line).
  \param[in] rho_ref, theta_ref : the reference line (typically s_d).
*/
void alignLineToReference(double &rho, double &theta, double rho_ref, double theta_ref);

/*!
  Same on a vpFeatureLine: only (rho, theta) change, the plane A, B, C, D is
  kept. This is consistent: under (rho, theta) -> (-rho, theta + pi) the
  vpFeatureLine interaction matrix with the same plane changes its rho row to
  its opposite and keeps its theta row, which is exactly the derivative of
  (-rho, theta + pi) (lambda_rho is unchanged, lambda_theta changes sign).

  \param[in,out] line : the line to rewrite (e.g. a tracked one).
  \param[in] reference : the line to align to (e.g. the desired one).
*/
void alignLineToReference(vpFeatureLine &line, const vpFeatureLine &reference);

} // namespace primservo
