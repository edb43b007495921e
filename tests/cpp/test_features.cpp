// Visual features of visp_ext (and the ViSP ones they sit beside): every
// interaction matrix against central finite differences of the feature's own
// projection, the line (rho, theta) convention, limb matching, and the
// reconstruction of spheres and cylinders from image data + known radius.

#include <FiniteDifference.h>

#include <visp_ext/CylinderFeatures.h>
#include <visp_ext/CylinderReconstruction.h>
#include <visp_ext/LineConvention.h>
#include <visp_ext/SphereFeature.h>
#include <visp_ext/SphereReconstruction.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpCircle.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpLine.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpSphere.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeEllipse.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

using primservo_test::AlignFunction;
using primservo_test::FeatureFunction;
using primservo_test::numericalInteraction;

namespace
{

// Finite-difference step (m and rad) and tolerance |L_num - L| <= kAbsTol + kRelTol |L|.
const double kStep = 1e-5;
const double kAbsTol = 1e-7;
const double kRelTol = 1e-6;

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg)
{
  return vpHomogeneousMatrix(tx, ty, tz, vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg));
}

vpColVector stack(const vpColVector &a, const vpColVector &b)
{
  vpColVector s(a);
  s.stack(b);
  return s;
}

vpColVector pointToCamera(const vpHomogeneousMatrix &cMo, double X, double Y, double Z)
{
  vpColVector oP(4);
  oP[0] = X;
  oP[1] = Y;
  oP[2] = Z;
  oP[3] = 1;
  vpColVector cP = cMo * oP;
  cP.resize(3, false);
  return cP;
}

vpColVector directionToCamera(const vpHomogeneousMatrix &cMo, double X, double Y, double Z)
{
  vpColVector o(3);
  o[0] = X;
  o[1] = Y;
  o[2] = Z;
  return cMo.getRotationMatrix() * o;
}

double distanceToLine(const vpColVector &point, const vpColVector &direction)
{
  return vpColVector::crossProd(point, direction).frobeniusNorm() / direction.frobeniusNorm();
}

/*! One feature type: its projection from the geometry, its analytical L, when a pose is usable. */
struct FeatureCase {
  double distance = 1.0; // nominal (desired) depth of the primitive
  FeatureFunction features;
  std::function<vpMatrix(const vpHomogeneousMatrix &)> interaction;
  AlignFunction align;
  std::function<bool(const vpHomogeneousMatrix &)> valid;
};

void alignLinePairs(vpColVector &s, const vpColVector &s_ref)
{
  for (unsigned int k = 0; k + 1 < s.size(); k += 2) {
    primservo::alignLineToReference(s[k], s[k + 1], s_ref[k], s_ref[k + 1]);
  }
}

FeatureCase makeCase(const std::string &name)
{
  FeatureCase c;
  if (name == "point") {
    c.distance = 1.0;
    auto features = [](const vpHomogeneousMatrix &cMo, vpFeaturePoint &fp) {
      vpPoint P(0.05, -0.03, 0.02);
      P.track(cMo);
      vpFeatureBuilder::create(fp, P);
    };
    c.features = [features](const vpHomogeneousMatrix &cMo) {
      vpFeaturePoint fp;
      features(cMo, fp);
      return fp.get_s();
    };
    c.interaction = [features](const vpHomogeneousMatrix &cMo) {
      vpFeaturePoint fp;
      features(cMo, fp);
      return fp.interaction();
    };
    c.valid = [](const vpHomogeneousMatrix &cMo) { return pointToCamera(cMo, 0.05, -0.03, 0.02)[2] > 0.2; };
  } else if (name == "line") {
    // the line x = 0.05, z = 0 of the object frame (along oY), given by two planes
    c.distance = 1.0;
    auto features = [](const vpHomogeneousMatrix &cMo, vpFeatureLine &fl) {
      vpLine line;
      line.setWorldCoordinates(0, 0, 1, 0, 1, 0, 0, -0.05);
      line.track(cMo);
      vpFeatureBuilder::create(fl, line);
    };
    c.features = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureLine fl;
      features(cMo, fl);
      return fl.get_s();
    };
    c.interaction = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureLine fl;
      features(cMo, fl);
      return fl.interaction();
    };
    c.align = alignLinePairs;
    c.valid = [](const vpHomogeneousMatrix &cMo) {
      return distanceToLine(pointToCamera(cMo, 0.05, 0, 0), directionToCamera(cMo, 0, 1, 0)) > 0.2;
    };
  } else if (name == "cylinder") {
    // paper section 4.1: r = 4 cm, axis oY through the object origin
    c.distance = 1.0;
    auto features = [](const vpHomogeneousMatrix &cMo, vpFeatureLine &l1, vpFeatureLine &l2) {
      primservo::buildCylinderLimbs(vpCylinder(0, 1, 0, 0, 0, 0, 0.04), cMo, l1, l2);
    };
    c.features = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureLine l1, l2;
      features(cMo, l1, l2);
      return stack(l1.get_s(), l2.get_s());
    };
    c.interaction = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureLine l1, l2;
      features(cMo, l1, l2);
      vpMatrix L = l1.interaction();
      L.stack(l2.interaction());
      return L;
    };
    c.align = [](vpColVector &s, const vpColVector &s_ref) {
      primservo::CylinderLimbs limbs{s[0], s[1], s[2], s[3]};
      primservo::alignLimbsToDesired(limbs, primservo::CylinderLimbs{s_ref[0], s_ref[1], s_ref[2], s_ref[3]});
      s[0] = limbs.rho1;
      s[1] = limbs.theta1;
      s[2] = limbs.rho2;
      s[3] = limbs.theta2;
    };
    c.valid = [](const vpHomogeneousMatrix &cMo) {
      return distanceToLine(pointToCamera(cMo, 0, 0, 0), directionToCamera(cMo, 0, 1, 0)) > 0.2;
    };
  } else if (name == "sphere" || name == "ellipse_sphere") {
    // paper section 4.2: r = 1.8 cm at 50 cm
    c.distance = 0.5;
    const bool ours = name == "sphere";
    c.features = [ours](const vpHomogeneousMatrix &cMo) {
      vpSphere sphere(0, 0, 0, 0.018);
      sphere.track(cMo);
      if (ours) {
        primservo::SphereFeature sf;
        sf.buildFrom(sphere);
        return sf.get_s();
      }
      vpFeatureEllipse fe;
      vpFeatureBuilder::create(fe, sphere);
      return fe.get_s();
    };
    c.interaction = [ours](const vpHomogeneousMatrix &cMo) {
      vpSphere sphere(0, 0, 0, 0.018);
      sphere.track(cMo);
      if (ours) {
        primservo::SphereFeature sf;
        sf.buildFrom(sphere);
        return sf.interaction();
      }
      vpFeatureEllipse fe;
      vpFeatureBuilder::create(fe, sphere);
      return fe.interaction();
    };
    c.valid = [](const vpHomogeneousMatrix &cMo) { return pointToCamera(cMo, 0, 0, 0)[2] > 0.018 + 0.1; };
  } else if (name == "ellipse_circle") {
    // a circle of radius 5 cm in the plane oZ = 0, centred at the object origin
    c.distance = 0.6;
    auto features = [](const vpHomogeneousMatrix &cMo, vpFeatureEllipse &fe) {
      vpCircle circle(0, 0, 1, 0, 0, 0, 0.05);
      circle.track(cMo);
      vpFeatureBuilder::create(fe, circle);
    };
    c.features = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureEllipse fe;
      features(cMo, fe);
      return fe.get_s();
    };
    c.interaction = [features](const vpHomogeneousMatrix &cMo) {
      vpFeatureEllipse fe;
      features(cMo, fe);
      return fe.interaction();
    };
    c.valid = [](const vpHomogeneousMatrix &cMo) {
      const vpColVector centre = pointToCamera(cMo, 0, 0, 0), normal = directionToCamera(cMo, 0, 0, 1);
      return centre[2] > 0.05 + 0.1 && std::fabs(vpColVector::dotProd(centre, normal)) > 0.1;
    };
  }
  return c;
}

const int kNamedPoses = 3;
const int kRandomPoses = 6;

/*! Pose k: 0 desired, 1-2 oblique, then random (fixed seed), each usable for the case. */
vpHomogeneousMatrix testPose(const FeatureCase &c, int k)
{
  const double z = c.distance;
  if (k == 0)
    return pose(0, 0, z, 0, 0, 0);
  if (k == 1)
    return pose(0.03, -0.02, z, 60, 0, 0);
  if (k == 2)
    return pose(-0.05, 0.04, 1.2 * z, 30, 50, 40);
  std::mt19937 rng(20240601u + static_cast<unsigned>(k));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (;;) {
    vpColVector u(3);
    for (unsigned int i = 0; i < 3; i++)
      u[i] = unit(rng);
    if (u.frobeniusNorm() < 0.1)
      continue;
    u.normalize();
    const double angle = vpMath::rad(70.0) * 0.5 * (1.0 + unit(rng));
    const vpThetaUVector tu(angle * u[0], angle * u[1], angle * u[2]);
    const vpTranslationVector t(0.1 * z * unit(rng), 0.1 * z * unit(rng), z * (1.1 + 0.4 * unit(rng)));
    const vpHomogeneousMatrix cMo(t, tu);
    if (c.valid(cMo))
      return cMo;
  }
}

void expectMatrixNear(const vpMatrix &expected, const vpMatrix &actual, double abs_tol, double rel_tol,
                      const std::string &what)
{
  ASSERT_EQ(expected.getRows(), actual.getRows()) << what;
  ASSERT_EQ(expected.getCols(), actual.getCols()) << what;
  for (unsigned int i = 0; i < expected.getRows(); i++)
    for (unsigned int j = 0; j < expected.getCols(); j++)
      EXPECT_NEAR(expected[i][j], actual[i][j], abs_tol + rel_tol * std::fabs(expected[i][j]))
          << what << " entry (" << i << ", " << j << ")\nexpected\n"
          << expected << "\nactual\n"
          << actual;
}

class InteractionMatrixVsFiniteDifferences : public ::testing::TestWithParam<std::tuple<std::string, int>>
{
};

TEST_P(InteractionMatrixVsFiniteDifferences, AnalyticalMatchesNumerical)
{
  const FeatureCase c = makeCase(std::get<0>(GetParam()));
  const vpHomogeneousMatrix cMo = testPose(c, std::get<1>(GetParam()));
  ASSERT_TRUE(c.valid(cMo));
  const vpMatrix L = c.interaction(cMo);
  const vpMatrix L_num = numericalInteraction(c.features, cMo, kStep, c.align);
  std::ostringstream what;
  what << std::get<0>(GetParam()) << " at cMo =\n" << cMo;
  expectMatrixNear(L_num, L, kAbsTol, kRelTol, what.str());
}

INSTANTIATE_TEST_SUITE_P(AllFeatures, InteractionMatrixVsFiniteDifferences,
                         ::testing::Combine(::testing::Values("point", "line", "cylinder", "sphere", "ellipse_sphere",
                                                              "ellipse_circle"),
                                            ::testing::Range(0, kNamedPoses + kRandomPoses)),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, int>> &info) {
                           const int k = std::get<1>(info.param);
                           const std::string where =
                               k == 0 ? "desired" : (k < kNamedPoses ? "oblique" + std::to_string(k)
                                                                     : "random" + std::to_string(k - kNamedPoses));
                           return std::get<0>(info.param) + "_" + where;
                         });

// The sign convention of the finite differences: with it the point matrix is the paper's eq. (4).
TEST(FiniteDifferenceConvention, PointMatchesPaperEq4)
{
  const vpHomogeneousMatrix cMo = pose(0.1, -0.05, 0.8, 10, 20, 30);
  const FeatureCase c = makeCase("point");
  const vpColVector cP = pointToCamera(cMo, 0.05, -0.03, 0.02);
  const double z = cP[2], X = cP[0] / z, Y = cP[1] / z;
  vpMatrix L_paper(2, 6);
  const double row0[6] = {-1 / z, 0, X / z, X * Y, -(1 + X * X), Y};
  const double row1[6] = {0, -1 / z, Y / z, 1 + Y * Y, -X * Y, -X};
  for (unsigned int j = 0; j < 6; j++) {
    L_paper[0][j] = row0[j];
    L_paper[1][j] = row1[j];
  }
  expectMatrixNear(L_paper, numericalInteraction(c.features, cMo, kStep), kAbsTol, kRelTol, "eq. (4)");
}

// ---------------------------------------------------------------- LineConvention

TEST(LineConvention, FlipsToTheReferenceRepresentation)
{
  double rho = 0.2, theta = M_PI + 0.1; // the line (-0.2, 0.1)
  primservo::alignLineToReference(rho, theta, -0.19, 0.0);
  EXPECT_NEAR(rho, -0.2, 1e-15);
  EXPECT_NEAR(theta, 0.1, 1e-15);

  rho = -0.3;
  theta = -M_PI + 0.05; // close to the reference pi once wrapped: no flip
  primservo::alignLineToReference(rho, theta, -0.3, M_PI);
  EXPECT_NEAR(rho, -0.3, 1e-15);
  EXPECT_NEAR(theta, M_PI + 0.05, 1e-15);

  rho = 0.3;
  theta = 0.02; // same line as (-0.3, pi + 0.02)
  primservo::alignLineToReference(rho, theta, -0.3, M_PI);
  EXPECT_NEAR(rho, -0.3, 1e-15);
  EXPECT_NEAR(theta, M_PI + 0.02, 1e-15);
}

TEST(LineConvention, AlignedLineIsTheSameLineAndClose)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 0; n < 1000; n++) {
    const double rho0 = unit(rng), theta0 = 4 * M_PI * unit(rng);
    const double rho_ref = unit(rng), theta_ref = M_PI * unit(rng);
    double rho = rho0, theta = theta0;
    primservo::alignLineToReference(rho, theta, rho_ref, theta_ref);
    EXPECT_LE(std::fabs(theta - theta_ref), M_PI / 2 + 1e-12);
    // same line: (cos, sin, -rho) equal up to sign
    const double sign = std::cos(theta - theta0) > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(std::cos(theta), sign * std::cos(theta0), 1e-12);
    EXPECT_NEAR(std::sin(theta), sign * std::sin(theta0), 1e-12);
    EXPECT_NEAR(rho, sign * rho0, 1e-12);
  }
}

// Flipping (rho, theta) -> (-rho, theta + pi) with the same plane keeps ViSP's L consistent:
// rho row changes sign, theta row is unchanged -- the derivatives of (-rho, theta + pi).
TEST(LineConvention, FlippedFeatureKeepsAConsistentInteractionMatrix)
{
  vpFeatureLine line, reference;
  line.buildFrom(0.15, 0.4, 0.1, -0.2, 1.0, -0.9);
  reference.buildFrom(-0.15, 0.4 + M_PI, 0.0, 0.0, 1.0, -1.0);
  const vpMatrix L = line.interaction();
  primservo::alignLineToReference(line, reference);
  EXPECT_NEAR(line.getRho(), -0.15, 1e-15);
  EXPECT_NEAR(line.getTheta(), 0.4 + M_PI, 1e-15);
  const vpMatrix L_flipped = line.interaction();
  for (unsigned int j = 0; j < 6; j++) {
    EXPECT_NEAR(L_flipped[0][j], -L[0][j], 1e-15);
    EXPECT_NEAR(L_flipped[1][j], L[1][j], 1e-15);
  }
}

// ---------------------------------------------------------------- Cylinder limbs

TEST(CylinderLimbs, LimbPlanesAreTangentAndCylinderIsOnTheNormalSide)
{
  for (int k = 0; k < kNamedPoses + kRandomPoses; k++) {
    const FeatureCase c = makeCase("cylinder");
    const vpHomogeneousMatrix cMo = testPose(c, k);
    vpCylinder cylinder(0, 1, 0, 0, 0, 0, 0.04);
    cylinder.track(cMo);
    const vpColVector axis_point = pointToCamera(cMo, 0, 0, 0), axis_dir = directionToCamera(cMo, 0, 1, 0);
    const double rhos[2] = {cylinder.getRho1(), cylinder.getRho2()};
    const double thetas[2] = {cylinder.getTheta1(), cylinder.getTheta2()};
    for (int i = 0; i < 2; i++) {
      vpColVector n(3);
      n[0] = std::cos(thetas[i]);
      n[1] = std::sin(thetas[i]);
      n[2] = -rhos[i];
      n.normalize();
      EXPECT_NEAR(vpColVector::dotProd(n, axis_dir), 0.0, 1e-12) << "pose " << k << " limb " << i + 1;
      // the axis at distance r, on the side of the normal: x cos + y sin - rho > 0 inside
      EXPECT_NEAR(vpColVector::dotProd(n, axis_point), 0.04, 1e-12) << "pose " << k << " limb " << i + 1;
    }
  }
}

TEST(CylinderLimbs, AlignRecoversShuffledAndFlippedLimbs)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const primservo::CylinderLimbs desired = primservo::desiredCylinderLimbs(0.04, 1.0);
  for (int k = 0; k < kNamedPoses + kRandomPoses; k++) {
    // a pose near the desired one: limbs within a few degrees of s_d
    const vpHomogeneousMatrix cMo = pose(0.02 * unit(rng), 0.02 * unit(rng), 1 + 0.1 * unit(rng), 5 * unit(rng),
                                         5 * unit(rng), 5 * unit(rng));
    vpFeatureLine l1, l2;
    primservo::buildCylinderLimbs(vpCylinder(0, 1, 0, 0, 0, 0, 0.04), cMo, l1, l2);
    primservo::CylinderLimbs truth{l1.getRho(), l1.getTheta(), l2.getRho(), l2.getTheta()};
    primservo::alignLimbsToDesired(truth, desired);
    for (int variant = 0; variant < 8; variant++) {
      primservo::CylinderLimbs tracked = truth;
      if (variant & 1) {
        tracked.rho1 = -tracked.rho1;
        tracked.theta1 += M_PI;
      }
      if (variant & 2) {
        tracked.rho2 = -tracked.rho2;
        tracked.theta2 -= 3 * M_PI;
      }
      if (variant & 4) {
        std::swap(tracked.rho1, tracked.rho2);
        std::swap(tracked.theta1, tracked.theta2);
      }
      const bool swapped = primservo::alignLimbsToDesired(tracked, desired);
      EXPECT_EQ(swapped, (variant & 4) != 0);
      EXPECT_NEAR(tracked.rho1, truth.rho1, 1e-12);
      EXPECT_NEAR(tracked.theta1, truth.theta1, 1e-12);
      EXPECT_NEAR(tracked.rho2, truth.rho2, 1e-12);
      EXPECT_NEAR(tracked.theta2, truth.theta2, 1e-12);
    }
  }
}

TEST(CylinderLimbs, AlignFeaturesSwapsPlanesWithTheLines)
{
  // tracked in the wrong order: first the right limb X = 0.04 (plane P2), then the left one X = -0.04 (plane P1)
  vpFeatureLine l1, l2, d1, d2;
  l1.buildFrom(0.04, 0.01, 0, 0, 2, -1);
  l2.buildFrom(-0.04, 0.0, 0, 0, 1, -1);
  d1.buildFrom(-0.04, 0.0); // paper eq. (15): left limb (rho_d, 0), right limb (rho_d, pi)
  d2.buildFrom(-0.04, M_PI);
  const vpMatrix L_left = l2.interaction();
  EXPECT_TRUE(primservo::alignLimbsToDesired(l1, l2, d1, d2));
  EXPECT_NEAR(l1.getRho(), -0.04, 1e-15);
  EXPECT_NEAR(l1.getTheta(), 0.0, 1e-15);
  EXPECT_NEAR(l2.getRho(), -0.04, 1e-15);
  EXPECT_NEAR(l2.getTheta(), M_PI + 0.01, 1e-15);
  const vpMatrix L1 = l1.interaction(); // the left limb's plane came with it
  for (unsigned int i = 0; i < 2; i++)
    for (unsigned int j = 0; j < 6; j++)
      EXPECT_NEAR(L1[i][j], L_left[i][j], 1e-15);
}

// ---------------------------------------------------------------- Sphere feature

TEST(SphereFeature, MuIsTwiceTheSumOfViSPMomentsAndSelectionsPickRows)
{
  vpSphere sphere(0, 0, 0, 0.018);
  sphere.track(pose(0.05, -0.03, 0.45, 10, -20, 5));
  primservo::SphereFeature sf;
  sf.buildFrom(sphere);
  EXPECT_NEAR(sf.getXc(), sphere.get_x(), 1e-15);
  EXPECT_NEAR(sf.getYc(), sphere.get_y(), 1e-15);
  EXPECT_NEAR(sf.getMu(), 2 * (sphere.get_n20() + sphere.get_n02()), 1e-15);
  EXPECT_EQ(sf.dimension_s(), 3u);

  const vpMatrix L = sf.interaction();
  const unsigned int selectors[3] = {primservo::SphereFeature::selectXc(), primservo::SphereFeature::selectYc(),
                                     primservo::SphereFeature::selectMu()};
  for (unsigned int i = 0; i < 3; i++) {
    const vpMatrix Li = sf.interaction(selectors[i]);
    ASSERT_EQ(Li.getRows(), 1u);
    for (unsigned int j = 0; j < 6; j++)
      EXPECT_EQ(Li[0][j], L[i][j]);
  }
  primservo::SphereFeature sd;
  sd.buildFrom(0, 0, 0.001, 0, 0, 2);
  const vpColVector e = sf.error(sd, primservo::SphereFeature::selectXc() | primservo::SphereFeature::selectMu());
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0], sf.getXc(), 1e-15);
  EXPECT_NEAR(e[1], sf.getMu() - 0.001, 1e-15);
}

TEST(SphereFeature, InteractionWithoutDepthThrows)
{
  primservo::SphereFeature fresh;
  EXPECT_THROW(fresh.interaction(), vpException);
  // A tracked ellipse gives no depth: building from one clears a depth set before.
  primservo::SphereFeature sf;
  sf.buildFrom(0.0, 0.0, 0.001, 0.0, 0.0, 0.0, 0.0, 2.0);
  EXPECT_NO_THROW(sf.interaction());
  vpImage<unsigned char> I(480, 640, 60);
  for (unsigned i = 0; i < 480; ++i)
    for (unsigned j = 0; j < 640; ++j)
      if (std::hypot(j - 320.0, i - 240.0) < 40) I[i][j] = 200;
  vpMe me;
  me.setRange(10);
  me.setThreshold(15000);
  me.setSampleStep(6);
  vpMeEllipse ellipse;
  ellipse.setMe(&me);
  ellipse.setDisplay(vpMeSite::NONE);
  vpColVector param(5);
  param[0] = 320, param[1] = 240, param[2] = 400, param[3] = 0, param[4] = 400;
  ellipse.initTracking(I, param);
  vpCameraParameters cam(800, 800, 320, 240);
  sf.buildFrom(cam, ellipse);
  EXPECT_THROW(sf.interaction(), vpException);
}

TEST(SphereFeature, WorksInsideVpServo)
{
  vpSphere sphere(0, 0, 0, 0.018);
  sphere.track(pose(0.05, -0.03, 0.6, 10, -20, 5));
  primservo::SphereFeature s;
  s.buildFrom(sphere);
  vpSphere desired_sphere(0, 0, 0, 0.018);
  desired_sphere.track(pose(0, 0, 0.5, 0, 0, 0));
  primservo::SphereFeature s_d;
  s_d.buildFrom(desired_sphere);

  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  task.addFeature(s, s_d);
  const vpColVector v = task.computeControlLaw();
  ASSERT_EQ(v.size(), 6u);
  const vpColVector e = task.getError();
  ASSERT_EQ(e.size(), 3u);
  // v = -lambda L^+ e
  const vpColVector expected = -0.5 * s.interaction().pseudoInverse() * (s.get_s() - s_d.get_s());
  for (unsigned int i = 0; i < 6; i++)
    EXPECT_NEAR(v[i], expected[i], 1e-12);
}

// A rendered sphere tracked by vpMeEllipse: pixel centre and moments converted to
// normalised ones (px != py and an ellipse elongated along u catch a swapped conversion).
TEST(SphereFeature, FromTrackedEllipseMatchesTheGeometry)
{
  const vpCameraParameters cam(500, 400, 320, 240);
  vpSphere sphere(0, 0, 0, 0.05);
  sphere.track(pose(0.4, 0.05, 0.8, 0, 0, 0));
  primservo::SphereFeature truth;
  truth.buildFrom(sphere);
  ASSERT_GT(truth.get_n20(), 1.15 * truth.get_n02()); // visibly elongated along x

  // render: dark disc on a bright background
  const double det = truth.get_n20() * truth.get_n02() - truth.get_n11() * truth.get_n11();
  const double q11 = truth.get_n02() / (4 * det), q12 = -truth.get_n11() / (4 * det), q22 = truth.get_n20() / (4 * det);
  vpImage<unsigned char> I(480, 640, 200);
  for (unsigned int v = 0; v < I.getHeight(); v++)
    for (unsigned int u = 0; u < I.getWidth(); u++) {
      const double dx = (u - cam.get_u0()) / cam.get_px() - truth.getXc();
      const double dy = (v - cam.get_v0()) / cam.get_py() - truth.getYc();
      if (q11 * dx * dx + 2 * q12 * dx * dy + q22 * dy * dy <= 1.0)
        I[v][u] = 50;
    }
  // initial points on the contour: c + chol(4 Sigma) (cos t, sin t)
  const double l11 = std::sqrt(4 * truth.get_n20()), l21 = 4 * truth.get_n11() / l11;
  const double l22 = std::sqrt(4 * truth.get_n02() - l21 * l21);
  std::vector<vpImagePoint> contour;
  for (int k = 0; k < 8; k++) {
    const double t = 2 * M_PI * k / 8;
    const double x = truth.getXc() + l11 * std::cos(t), y = truth.getYc() + l21 * std::cos(t) + l22 * std::sin(t);
    contour.push_back(vpImagePoint(cam.get_v0() + cam.get_py() * y, cam.get_u0() + cam.get_px() * x));
  }
  vpMe me;
  me.setRange(10);
  me.setThreshold(10000);
  me.setSampleStep(3); // degrees in 3.5.0
  me.setMaskSize(5);
  vpMeEllipse ellipse;
  ellipse.setMe(&me);
  ellipse.initTracking(I, contour);
  ellipse.track(I);

  primservo::SphereFeature tracked;
  tracked.buildFrom(cam, ellipse);
  // within about a pixel on the centre, a few percent on the moments
  EXPECT_NEAR(tracked.getXc(), truth.getXc(), 1.0 / cam.get_px());
  EXPECT_NEAR(tracked.getYc(), truth.getYc(), 1.0 / cam.get_py());
  EXPECT_NEAR(tracked.get_n20(), truth.get_n20(), 0.03 * truth.get_n20());
  EXPECT_NEAR(tracked.get_n02(), truth.get_n02(), 0.03 * truth.get_n02());
  EXPECT_NEAR(tracked.get_n11(), truth.get_n11(), 0.03 * truth.get_n20());
  EXPECT_NEAR(tracked.getMu(), truth.getMu(), 0.03 * truth.getMu());
  // and its depth from the known radius is close to the true one
  primservo::setDepthFromRadius(tracked, 0.05);
  EXPECT_NEAR(tracked.getC(), truth.getC(), 0.05 * truth.getC());
}

// ---------------------------------------------------------------- Reconstruction

TEST(SphereReconstruction, RecoversTheCentreExactlyAtRandomPoses)
{
  const FeatureCase c = makeCase("sphere");
  for (int k = 0; k < kNamedPoses + kRandomPoses; k++) {
    const vpHomogeneousMatrix cMo = testPose(c, k);
    vpSphere sphere(0, 0, 0, 0.018);
    sphere.track(cMo);
    const vpColVector X0 = primservo::reconstructSphereCentre(sphere.get_x(), sphere.get_y(), sphere.get_n20(),
                                                              sphere.get_n11(), sphere.get_n02(), 0.018);
    EXPECT_NEAR(X0[0], sphere.getX(), 1e-9) << "pose " << k;
    EXPECT_NEAR(X0[1], sphere.getY(), 1e-9) << "pose " << k;
    EXPECT_NEAR(X0[2], sphere.getZ(), 1e-9) << "pose " << k;

    // the depth it gives makes the same interaction matrix as the geometry
    primservo::SphereFeature from_geometry, from_image;
    from_geometry.buildFrom(sphere);
    from_image.buildFrom(sphere.get_x(), sphere.get_y(), sphere.get_n20(), sphere.get_n11(), sphere.get_n02(), 0, 0,
                         0);
    primservo::setDepthFromRadius(from_image, 0.018);
    expectMatrixNear(from_geometry.interaction(), from_image.interaction(), 1e-9, 1e-9, "sphere L from image");
  }
}

TEST(CylinderReconstruction, RecoversTheAxisExactlyAtRandomPoses)
{
  const FeatureCase c = makeCase("cylinder");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < kNamedPoses + kRandomPoses; k++) {
    const vpHomogeneousMatrix cMo = testPose(c, k);
    vpCylinder cylinder(0, 1, 0, 0, 0, 0, 0.04);
    cylinder.track(cMo);
    const vpColVector origin = pointToCamera(cMo, 0, 0, 0); // on the axis, in front
    double rho1 = cylinder.getRho1(), theta1 = cylinder.getTheta1();
    double rho2 = cylinder.getRho2(), theta2 = cylinder.getTheta2();
    // the tracker's sign and order are arbitrary
    if (unit(rng) > 0) {
      rho1 = -rho1;
      theta1 += M_PI;
    }
    if (unit(rng) > 0) {
      std::swap(rho1, rho2);
      std::swap(theta1, theta2);
    }
    const primservo::CylinderAxis hinted = primservo::reconstructCylinderAxis(
        rho1, theta1, rho2, theta2, 0.04, origin[0] / origin[2], origin[1] / origin[2]);
    const primservo::CylinderAxis guessed = primservo::reconstructCylinderAxis(rho1, theta1, rho2, theta2, 0.04);
    for (const primservo::CylinderAxis *axis : {&hinted, &guessed}) {
      const double sign = vpColVector::dotProd(axis->direction, directionToCamera(cMo, 0, 1, 0)) > 0 ? 1.0 : -1.0;
      EXPECT_NEAR(sign * axis->direction[0], cylinder.getA(), 1e-9) << "pose " << k;
      EXPECT_NEAR(sign * axis->direction[1], cylinder.getB(), 1e-9) << "pose " << k;
      EXPECT_NEAR(sign * axis->direction[2], cylinder.getC(), 1e-9) << "pose " << k;
      EXPECT_NEAR(axis->point[0], cylinder.getX(), 1e-9) << "pose " << k;
      EXPECT_NEAR(axis->point[1], cylinder.getY(), 1e-9) << "pose " << k;
      EXPECT_NEAR(axis->point[2], cylinder.getZ(), 1e-9) << "pose " << k;
    }
    // with that axis the limb planes give the geometry's interaction matrix
    vpFeatureLine g1, g2;
    primservo::buildCylinderLimbs(cylinder, g1, g2);
    vpFeatureLine t1(g1), t2(g2);
    primservo::setLimbPlane(t1, hinted.point[0], hinted.point[1], hinted.point[2], 0.04);
    primservo::setLimbPlane(t2, hinted.point[0], hinted.point[1], hinted.point[2], 0.04);
    expectMatrixNear(g1.interaction(), t1.interaction(), 1e-9, 1e-9, "limb 1 L from image");
    expectMatrixNear(g2.interaction(), t2.interaction(), 1e-9, 1e-9, "limb 2 L from image");
  }
}

} // namespace
