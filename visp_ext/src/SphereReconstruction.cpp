#include <visp_ext/SphereReconstruction.h>

#include <visp_ext/SphereFeature.h>

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMatrix.h>

namespace primservo
{

vpColVector reconstructSphereCentre(double xc, double yc, double n20, double n11, double n02, double r)
{
  const double det = n20 * n02 - n11 * n11;
  if (!(det > 0.0) || !(n20 > 0.0) || !(r > 0.0)) {
    throw vpException(vpException::badValue, "reconstructSphereCentre: expected n20 n02 - n11^2 > 0, n20 > 0, r > 0");
  }
  // Q = Sigma^-1 / 4
  const double q11 = n02 / (4.0 * det), q12 = -n11 / (4.0 * det), q22 = n20 / (4.0 * det);
  const double Qc0 = q11 * xc + q12 * yc, Qc1 = q12 * xc + q22 * yc;
  vpMatrix M(3, 3);
  M[0][0] = q11;
  M[0][1] = q12;
  M[1][0] = q12;
  M[1][1] = q22;
  M[0][2] = M[2][0] = -Qc0;
  M[1][2] = M[2][1] = -Qc1;
  M[2][2] = xc * Qc0 + yc * Qc1 - 1.0;

  vpColVector eigenvalues;
  vpMatrix eigenvectors; // one per column
  M.eigenValues(eigenvalues, eigenvectors);
  // M has two positive eigenvalues (equal for a sphere) and one negative: M ∝ cos^2(a) I - u u^T
  unsigned int k = 0;
  for (unsigned int i = 1; i < 3; i++) {
    if (eigenvalues[i] < eigenvalues[k])
      k = i;
  }
  const double lambda_u = eigenvalues[k];
  const double lambda_perp = 0.5 * (eigenvalues[(k + 1) % 3] + eigenvalues[(k + 2) % 3]);
  if (!(lambda_u < 0.0) || !(lambda_perp > 0.0)) {
    throw vpException(vpException::badValue, "reconstructSphereCentre: conic is not a cone section");
  }
  // lambda_u / lambda_perp = -sin^2 / cos^2
  const double tan2 = -lambda_u / lambda_perp;
  const double sin_alpha = std::sqrt(tan2 / (1.0 + tan2));
  vpColVector u(3);
  for (unsigned int i = 0; i < 3; i++) {
    u[i] = eigenvectors[i][k];
  }
  u.normalize();
  if (u[2] < 0.0) {
    u = -u;
  }
  return (r / sin_alpha) * u;
}

vpColVector reconstructSphereCentre(const SphereFeature &feature, double r)
{
  return reconstructSphereCentre(feature.getXc(), feature.getYc(), feature.get_n20(), feature.get_n11(),
                                 feature.get_n02(), r);
}

void setDepthFromRadius(SphereFeature &feature, double r)
{
  const vpColVector X0 = reconstructSphereCentre(feature, r);
  feature.setSphereDepth(X0[0], X0[1], X0[2], r);
}

} // namespace primservo
