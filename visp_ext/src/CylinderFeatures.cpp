#include <visp_ext/CylinderFeatures.h>

#include <visp_ext/LineConvention.h>

#include <cmath>
#include <utility>

#include <visp3/core/vpException.h>
#include <visp3/visual_features/vpFeatureBuilder.h>

namespace primservo
{

CylinderLimbs cylinderLimbsFromPaper(double a, double b, double c, double x0, double y0, double z0, double r)
{
  // nearest axis point: remove the component along the axis (paper eq. (5): a x0 + b y0 + c z0 = 0)
  const double along = a * x0 + b * y0 + c * z0;
  x0 -= along * a;
  y0 -= along * b;
  z0 -= along * c;
  const double A2 = x0 * x0 + y0 * y0 + z0 * z0 - r * r;
  if (A2 <= 0.0) {
    throw vpException(vpException::fatalError, "cylinderLimbsFromPaper: the optical centre is inside the cylinder");
  }
  const double A = std::sqrt(A2);
  const double alpha = c * y0 - b * z0;
  const double beta = a * z0 - c * x0;
  const double gamma = b * x0 - a * y0;

  CylinderLimbs limbs;
  const double u1 = r * x0 / A - alpha, v1 = r * y0 / A - beta, w1 = r * z0 / A - gamma;
  const double N1 = std::sqrt(u1 * u1 + v1 * v1);
  limbs.theta1 = std::atan2(v1 / N1, u1 / N1);
  limbs.rho1 = -w1 / N1;

  const double u2 = r * x0 / A + alpha, v2 = r * y0 / A + beta, w2 = r * z0 / A + gamma;
  const double N2 = std::sqrt(u2 * u2 + v2 * v2);
  limbs.theta2 = std::atan2(v2 / N2, u2 / N2);
  limbs.rho2 = -w2 / N2;
  return limbs;
}

CylinderLimbs cylinderLimbsFromPaper(const vpCylinder &cylinder)
{
  return cylinderLimbsFromPaper(cylinder.getA(), cylinder.getB(), cylinder.getC(), cylinder.getX(), cylinder.getY(),
                                cylinder.getZ(), cylinder.getR());
}

CylinderLimbs desiredCylinderLimbs(double r, double zd)
{
  const double rho_d = -r / std::sqrt(zd * zd - r * r);
  CylinderLimbs limbs;
  limbs.rho1 = rho_d;
  limbs.theta1 = 0.0;
  limbs.rho2 = rho_d;
  limbs.theta2 = M_PI;
  return limbs;
}

void setLimbPlane(vpFeatureLine &limb, double x0, double y0, double z0, double r)
{
  const double A2 = x0 * x0 + y0 * y0 + z0 * z0 - r * r;
  limb.setABCD(x0, y0, z0, -A2);
}

void buildCylinderLimbs(const vpCylinder &cylinder, vpFeatureLine &limb1, vpFeatureLine &limb2)
{
  vpFeatureBuilder::create(limb1, cylinder, vpCylinder::line1);
  vpFeatureBuilder::create(limb2, cylinder, vpCylinder::line2);
}

void buildCylinderLimbs(const vpCylinder &cylinder, const vpHomogeneousMatrix &cMo, vpFeatureLine &limb1,
                        vpFeatureLine &limb2)
{
  vpCylinder moved(cylinder);
  moved.changeFrame(cMo);
  moved.projection();
  buildCylinderLimbs(moved, limb1, limb2);
}

namespace
{
double squaredError(double rho, double theta, double rho_d, double theta_d)
{
  return (rho - rho_d) * (rho - rho_d) + (theta - theta_d) * (theta - theta_d);
}
} // namespace

bool alignLimbsToDesired(CylinderLimbs &limbs, const CylinderLimbs &desired)
{
  CylinderLimbs kept = limbs;
  alignLineToReference(kept.rho1, kept.theta1, desired.rho1, desired.theta1);
  alignLineToReference(kept.rho2, kept.theta2, desired.rho2, desired.theta2);

  CylinderLimbs swapped;
  swapped.rho1 = limbs.rho2;
  swapped.theta1 = limbs.theta2;
  swapped.rho2 = limbs.rho1;
  swapped.theta2 = limbs.theta1;
  alignLineToReference(swapped.rho1, swapped.theta1, desired.rho1, desired.theta1);
  alignLineToReference(swapped.rho2, swapped.theta2, desired.rho2, desired.theta2);

  const double e_kept = squaredError(kept.rho1, kept.theta1, desired.rho1, desired.theta1) +
                        squaredError(kept.rho2, kept.theta2, desired.rho2, desired.theta2);
  const double e_swapped = squaredError(swapped.rho1, swapped.theta1, desired.rho1, desired.theta1) +
                           squaredError(swapped.rho2, swapped.theta2, desired.rho2, desired.theta2);
  const bool swap = e_swapped < e_kept;
  limbs = swap ? swapped : kept;
  return swap;
}

bool alignLimbsToDesired(vpFeatureLine &limb1, vpFeatureLine &limb2, const vpFeatureLine &desired1,
                         const vpFeatureLine &desired2)
{
  CylinderLimbs limbs{limb1.getRho(), limb1.getTheta(), limb2.getRho(), limb2.getTheta()};
  const CylinderLimbs desired{desired1.getRho(), desired1.getTheta(), desired2.getRho(), desired2.getTheta()};
  const bool swap = alignLimbsToDesired(limbs, desired);
  if (swap) {
    vpFeatureLine tmp(limb1);
    limb1 = limb2;
    limb2 = tmp;
  }
  limb1.setRhoTheta(limbs.rho1, limbs.theta1);
  limb2.setRhoTheta(limbs.rho2, limbs.theta2);
  return swap;
}

} // namespace primservo
