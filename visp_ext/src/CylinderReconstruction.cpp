#include <visp_ext/CylinderReconstruction.h>

#include <cmath>

#include <visp3/core/vpException.h>

namespace primservo
{

namespace
{
vpColVector tangentPlaneNormal(double rho, double theta)
{
  vpColVector n(3);
  n[0] = std::cos(theta);
  n[1] = std::sin(theta);
  n[2] = -rho;
  return n.normalize();
}

CylinderAxis axisFromSides(const vpColVector &n1, const vpColVector &n2, double sigma1, double sigma2, double r)
{
  vpColVector d = vpColVector::crossProd(n1, n2);
  if (d.frobeniusNorm() < 1e-12) {
    throw vpException(vpException::badValue, "reconstructCylinderAxis: the two lines are the same line");
  }
  d.normalize();
  const vpColVector m1 = sigma1 * n1, m2 = sigma2 * n2;
  const vpColVector m2xd = vpColVector::crossProd(m2, d);
  const vpColVector dxm1 = vpColVector::crossProd(d, m1);
  const double det = vpColVector::dotProd(m1, m2xd);
  CylinderAxis axis;
  axis.direction = d;
  axis.point = (r / det) * (m2xd + dxm1);
  return axis;
}

double sideOf(const vpColVector &n, double x, double y)
{
  const double side = n[0] * x + n[1] * y + n[2];
  if (side == 0.0) {
    throw vpException(vpException::badValue, "reconstructCylinderAxis: the inside point is on a line");
  }
  return side > 0.0 ? 1.0 : -1.0;
}
} // namespace

CylinderAxis reconstructCylinderAxis(double rho1, double theta1, double rho2, double theta2, double r, double x_inside,
                                     double y_inside)
{
  const vpColVector n1 = tangentPlaneNormal(rho1, theta1), n2 = tangentPlaneNormal(rho2, theta2);
  return axisFromSides(n1, n2, sideOf(n1, x_inside, y_inside), sideOf(n2, x_inside, y_inside), r);
}

CylinderAxis reconstructCylinderAxis(double rho1, double theta1, double rho2, double theta2, double r)
{
  const vpColVector n1 = tangentPlaneNormal(rho1, theta1), n2 = tangentPlaneNormal(rho2, theta2);
  const double sigma2 = vpColVector::dotProd(n1, n2) < 0.0 ? 1.0 : -1.0; // narrower sector
  CylinderAxis axis = axisFromSides(n1, n2, 1.0, sigma2, r);
  if (axis.point[2] < 0.0) {
    axis = axisFromSides(n1, n2, -1.0, -sigma2, r);
  }
  return axis;
}

} // namespace primservo
