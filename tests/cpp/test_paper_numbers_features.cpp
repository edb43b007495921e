// The paper's numbers for its two experiments (section 4): desired features and
// interaction matrices of the cylinder (eq. (15), (16), (17)) and of the sphere
// (eq. (22), (23)), and the cylinder limbs of eq. (6) against vpCylinder.

#include <visp_ext/CylinderFeatures.h>
#include <visp_ext/SphereFeature.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpSphere.h>

namespace
{

vpMatrix matrix(unsigned int rows, const std::initializer_list<double> &values)
{
  vpMatrix M(rows, static_cast<unsigned int>(values.size()) / rows);
  unsigned int k = 0;
  for (double v : values) {
    M[k / M.getCols()][k % M.getCols()] = v;
    k++;
  }
  return M;
}

void expectNear(const vpMatrix &expected, const vpMatrix &actual, double tol, const char *what)
{
  ASSERT_EQ(expected.getRows(), actual.getRows()) << what;
  ASSERT_EQ(expected.getCols(), actual.getCols()) << what;
  for (unsigned int i = 0; i < expected.getRows(); i++)
    for (unsigned int j = 0; j < expected.getCols(); j++)
      EXPECT_NEAR(expected[i][j], actual[i][j], tol) << what << " entry (" << i << ", " << j << ")";
}

// ---------------------------------------------------------------- section 4.1, cylinder

const double kCylinderRadius = 0.04; // r = 4 cm
const double kCylinderDistance = 1.0; // zd = 1 m

// Vertical cylinder (axis along the camera y axis) at distance zd: paper eq. (14).
void desiredLimbs(vpFeatureLine &limb1, vpFeatureLine &limb2)
{
  const vpCylinder cylinder(0, 1, 0, 0, 0, 0, kCylinderRadius);
  primservo::buildCylinderLimbs(cylinder, vpHomogeneousMatrix(0, 0, kCylinderDistance, 0, 0, 0), limb1, limb2);
}

TEST(PaperCylinder, DesiredFeaturesAreEq15)
{
  const double r = kCylinderRadius, zd = kCylinderDistance;
  const double rho_d = -r / std::sqrt(zd * zd - r * r);
  vpFeatureLine limb1, limb2;
  desiredLimbs(limb1, limb2);
  // s_d = (rho_d, 0, rho_d, pi): vpCylinder gives it as is for the axis (0, 1, 0)
  EXPECT_NEAR(limb1.getRho(), rho_d, 1e-12);
  EXPECT_NEAR(limb1.getTheta(), 0.0, 1e-12);
  EXPECT_NEAR(limb2.getRho(), rho_d, 1e-12);
  EXPECT_NEAR(std::fabs(limb2.getTheta()), M_PI, 1e-12);

  const primservo::CylinderLimbs sd = primservo::desiredCylinderLimbs(r, zd);
  EXPECT_NEAR(sd.rho1, rho_d, 1e-15);
  EXPECT_EQ(sd.theta1, 0.0);
  EXPECT_NEAR(sd.rho2, rho_d, 1e-15);
  EXPECT_EQ(sd.theta2, M_PI);

  // the axis the other way round exchanges the limbs; alignment gives s_d back
  vpFeatureLine flipped1, flipped2;
  primservo::buildCylinderLimbs(vpCylinder(0, -1, 0, 0, 0, 0, r), vpHomogeneousMatrix(0, 0, zd, 0, 0, 0), flipped1,
                                flipped2);
  primservo::CylinderLimbs limbs{flipped1.getRho(), flipped1.getTheta(), flipped2.getRho(), flipped2.getTheta()};
  EXPECT_TRUE(primservo::alignLimbsToDesired(limbs, sd));
  EXPECT_NEAR(limbs.rho1, rho_d, 1e-12);
  EXPECT_NEAR(limbs.theta1, 0.0, 1e-12);
  EXPECT_NEAR(limbs.rho2, rho_d, 1e-12);
  EXPECT_NEAR(limbs.theta2, M_PI, 1e-12);
}

TEST(PaperCylinder, InteractionMatrixAtDesiredIsEq16AndKernelIsEq17)
{
  const double r = kCylinderRadius, zd = kCylinderDistance;
  const double rho_d = -r / std::sqrt(zd * zd - r * r);
  const double lambda_rho = -zd / (zd * zd - r * r);
  const double alpha_d = 1 + rho_d * rho_d;
  vpFeatureLine limb1, limb2;
  desiredLimbs(limb1, limb2);
  vpMatrix L = limb1.interaction();
  L.stack(limb2.interaction());

  const vpMatrix L_paper = matrix(4, {lambda_rho, 0, -lambda_rho * rho_d, 0, -alpha_d, 0,   //
                                      0, 0, 0, -rho_d, 0, -1,                               //
                                      -lambda_rho, 0, -lambda_rho * rho_d, 0, alpha_d, 0,  //
                                      0, 0, 0, rho_d, 0, -1});
  expectNear(L_paper, L, 1e-12, "eq. (16)");
  vpMatrix L_pinv;
  EXPECT_EQ(L.pseudoInverse(L_pinv, 1e-6), 4u);

  // eq. (17): translation along the axis, and turning around the cylinder
  const vpMatrix kernel = matrix(6, {0, alpha_d, 1, 0, 0, 0, 0, 0, 0, lambda_rho, 0, 0});
  expectNear(vpMatrix(4, 2, 0.0), L * kernel, 1e-12, "L (T*) = 0");
}

// eq. (6) (in the convention of eq. (15)) against vpCylinder at random poses, after alignment.
TEST(PaperCylinder, LimbsFromEq6EqualVpCylinderAtRandomPoses)
{
  std::mt19937 rng(1994);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  while (checked < 20) {
    const vpHomogeneousMatrix cMo(0.3 * unit(rng), 0.3 * unit(rng), 1.0 + 0.5 * unit(rng), M_PI * unit(rng),
                                  M_PI * unit(rng), M_PI * unit(rng));
    vpCylinder cylinder(0, 1, 0, 0.01, 0.5 * unit(rng), -0.02, kCylinderRadius);
    cylinder.changeFrame(cMo);
    const double distance = std::sqrt(cylinder.getX() * cylinder.getX() + cylinder.getY() * cylinder.getY() +
                                      cylinder.getZ() * cylinder.getZ());
    if (distance < 3 * kCylinderRadius)
      continue;
    cylinder.projection();
    primservo::CylinderLimbs visp{cylinder.getRho1(), cylinder.getTheta1(), cylinder.getRho2(), cylinder.getTheta2()};
    const primservo::CylinderLimbs paper = primservo::cylinderLimbsFromPaper(cylinder);
    primservo::alignLimbsToDesired(visp, paper);
    EXPECT_NEAR(visp.rho1, paper.rho1, 1e-12);
    EXPECT_NEAR(visp.theta1, paper.theta1, 1e-12);
    EXPECT_NEAR(visp.rho2, paper.rho2, 1e-12);
    EXPECT_NEAR(visp.theta2, paper.theta2, 1e-12);

    // the paper's eq. (7) with these limbs is ViSP's line interaction with the limb plane
    const double x0 = cylinder.getX(), y0 = cylinder.getY(), z0 = cylinder.getZ();
    const double A2 = x0 * x0 + y0 * y0 + z0 * z0 - kCylinderRadius * kCylinderRadius;
    const double rhos[2] = {paper.rho1, paper.rho2}, thetas[2] = {paper.theta1, paper.theta2};
    for (int i = 0; i < 2; i++) {
      const double rho = rhos[i], c = std::cos(thetas[i]), s = std::sin(thetas[i]);
      const double lambda_rho = -(x0 * rho * c + y0 * rho * s + z0) / A2;
      const double lambda_theta = (y0 * c - x0 * s) / A2;
      const double alpha = 1 + rho * rho;
      const vpMatrix L_eq7 = matrix(2, {lambda_rho * c, lambda_rho * s, -lambda_rho * rho, alpha * s, -alpha * c, 0,
                                        lambda_theta * c, lambda_theta * s, -lambda_theta * rho, -rho * c, -rho * s,
                                        -1});
      vpFeatureLine limb;
      limb.buildFrom(rho, thetas[i]);
      primservo::setLimbPlane(limb, x0, y0, z0, kCylinderRadius);
      expectNear(L_eq7, limb.interaction(), 1e-12, "eq. (7)");
    }
    checked++;
  }
}

// ---------------------------------------------------------------- section 4.2, sphere

const double kSphereRadius = 0.018;  // r = 1.8 cm
const double kSphereDistance = 0.5;  // zd = 50 cm

primservo::SphereFeature desiredSphere()
{
  vpSphere sphere(0, 0, 0, kSphereRadius);
  sphere.track(vpHomogeneousMatrix(0, 0, kSphereDistance, 0, 0, 0));
  primservo::SphereFeature s_d;
  s_d.buildFrom(sphere);
  return s_d;
}

TEST(PaperSphere, DesiredFeatures)
{
  const double r = kSphereRadius, zd = kSphereDistance;
  const double mu_d = r * r / (zd * zd - r * r);
  const primservo::SphereFeature s_d = desiredSphere();
  EXPECT_NEAR(s_d.getXc(), 0.0, 1e-15);
  EXPECT_NEAR(s_d.getYc(), 0.0, 1e-15);
  EXPECT_NEAR(s_d.getMu(), mu_d, 1e-15);
  // a circle: ViSP's n20 = n02 = mu_d / 4
  EXPECT_NEAR(s_d.get_n20(), mu_d / 4, 1e-16);
  EXPECT_NEAR(s_d.get_n02(), mu_d / 4, 1e-16);
  EXPECT_NEAR(s_d.get_n11(), 0.0, 1e-16);
}

// Exact L at s_d, derived by hand: a sphere (X0, 0, Z0) images to a circle-like
// ellipse of centre Xc = X0 Z0 / (Z0^2 - r^2) and, on the axis, mu = r^2/(Z0^2 - r^2);
// with dX0/dt = -vx - wy Z0 and dZ0/dt = -vz:
//   dXc/dvx = -zd/(zd^2 - r^2), dXc/dwy = -zd^2/(zd^2 - r^2) = -(1 + mu_d),
//   dmu/dvz = 2 r^2 zd/(zd^2 - r^2)^2 = 2 mu_d zd/(zd^2 - r^2).
// The paper's eq. (22) has -1/zd and 2 mu_d/zd: it drops r^2 against zd^2.
TEST(PaperSphere, ExactInteractionAtDesiredAndEq22)
{
  const double r = kSphereRadius, zd = kSphereDistance;
  const double mu_d = r * r / (zd * zd - r * r);
  const double k = zd / (zd * zd - r * r);
  primservo::SphereFeature s_d = desiredSphere();
  const vpMatrix L = s_d.interaction();

  const vpMatrix L_exact = matrix(3, {-k, 0, 0, 0, -(1 + mu_d), 0,  //
                                      0, -k, 0, 1 + mu_d, 0, 0,     //
                                      0, 0, 2 * mu_d * k, 0, 0, 0});
  expectNear(L_exact, L, 1e-12, "exact L at s_d");

  const vpMatrix L_paper = matrix(3, {-1 / zd, 0, 0, 0, -1 - mu_d, 0,  //
                                      0, -1 / zd, 0, 1 + mu_d, 0, 0,   //
                                      0, 0, 2 * mu_d / zd, 0, 0, 0});
  // the paper's approximation: relative error r^2/(zd^2 - r^2) = mu_d on the depth terms
  const double approximation = r * r / (zd * zd);
  for (unsigned int i = 0; i < 3; i++)
    for (unsigned int j = 0; j < 6; j++)
      EXPECT_NEAR(L_paper[i][j], L[i][j], 1.01 * approximation * std::fabs(L[i][j]) + 1e-15)
          << "eq. (22) entry (" << i << ", " << j << ")";
  // and it is an approximation: the depth terms do differ
  EXPECT_GT(std::fabs(L_paper[0][0] - L[0][0]), 0.5 * approximation * std::fabs(L[0][0]));

  // The same from (Xc, Yc, mu) only, as a desired value without the geometry.
  primservo::SphereFeature from_values;
  from_values.buildFrom(0.0, 0.0, mu_d, 0.0, 0.0, zd / (zd * zd - r * r));
  expectNear(L_exact, from_values.interaction(), 1e-12, "L from (0, 0, mu_d)");
}

// eq. (23): the rotations are free. With the exact L the rotation about y is
// compensated by vx = zd (turning around the sphere centre); the paper's zd (1 + mu_d)
// is the same to first order in r^2/zd^2.
TEST(PaperSphere, KernelIsEq23)
{
  const double r = kSphereRadius, zd = kSphereDistance;
  const double mu_d = r * r / (zd * zd - r * r);
  primservo::SphereFeature s_d = desiredSphere();
  const vpMatrix L = s_d.interaction();
  vpMatrix L_pinv;
  EXPECT_EQ(L.pseudoInverse(L_pinv, 1e-6), 3u);
  const vpMatrix kernel_exact = matrix(6, {0, zd, 0, 0, 0, zd, 0, 0, 0, 0, 0, 1, 0, -1, 0, 1, 0, 0});
  expectNear(vpMatrix(3, 3, 0.0), L * kernel_exact, 1e-12, "exact kernel");
  const vpMatrix kernel_paper = matrix(6, {0, zd * (1 + mu_d), 0, 0, 0, zd * (1 + mu_d), 0, 0, 0, 0, 0, 1, 0, -1, 0,
                                           1, 0, 0});
  const vpMatrix residual = L * kernel_paper;
  for (unsigned int i = 0; i < 3; i++)
    for (unsigned int j = 0; j < 3; j++)
      EXPECT_NEAR(residual[i][j], 0.0, 2 * (1 + mu_d) * r * r / (zd * zd));
}

} // namespace
