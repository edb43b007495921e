#include <visp_ext/LineConvention.h>

#include <cmath>

namespace primservo
{

double wrapAngle(double angle) { return std::remainder(angle, 2.0 * M_PI); }

void alignLineToReference(double &rho, double &theta, double rho_ref, double theta_ref)
{
  double dtheta = wrapAngle(theta - theta_ref);
  const double gap = std::fabs(dtheta) - M_PI / 2.0;
  const bool flip = gap > 0.0 || (gap == 0.0 && std::fabs(-rho - rho_ref) < std::fabs(rho - rho_ref));
  if (flip) {
    rho = -rho;
    dtheta = wrapAngle(dtheta + M_PI);
  }
  theta = theta_ref + dtheta;
}

void alignLineToReference(vpFeatureLine &line, const vpFeatureLine &reference)
{
  double rho = line.getRho();
  double theta = line.getTheta();
  alignLineToReference(rho, theta, reference.getRho(), reference.getTheta());
  line.setRhoTheta(rho, theta);
}

} // namespace primservo
