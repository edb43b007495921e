// Virtual linkage (paper eq. 8, 17, 23) of the classical tasks: the kernel's
// dimension, its directions and the linkage name.
#include <gtest/gtest.h>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpSphere.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include "visp_ext/Linkage.h"

using namespace primservo;

namespace {

vpMatrix pointInteraction(double X, double Y, double Z) {
  vpPoint p(X, Y, Z);
  p.track(vpHomogeneousMatrix());
  vpFeaturePoint s;
  vpFeatureBuilder::create(s, p);
  s.set_Z(p.get_Z());
  return s.interaction();
}

void expectInKernel(const vpMatrix &L, const LinkageAnalysis &a) {
  const vpMatrix K = a.kernel();
  EXPECT_LT((L * K).frobeniusNorm(), 1e-9);
  for (unsigned j = 0; j < K.getCols(); ++j) EXPECT_NEAR(K.getCol(j).frobeniusNorm(), 1.0, 1e-12);
}

}  // namespace

TEST(Linkage, OnePointLeavesFourMotions) {
  const vpMatrix L = pointInteraction(0.0, 0.0, 1.0);
  const LinkageAnalysis a = analyseLinkage(L);
  EXPECT_EQ(a.rank, 2u);
  ASSERT_EQ(a.free_motions.size(), 4u);
  expectInKernel(L, a);
  EXPECT_EQ(a.name, "linear annular");
  EXPECT_EQ(a.free_motions[0].description, "translation along z");
  // The three rotations are about axes through the point (0, 0, 1).
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(a.free_motions[k].kind, FreeMotion::Kind::Rotation);
    EXPECT_NEAR(a.free_motions[k].point[2], 1.0, 1e-9);
  }
}

TEST(Linkage, FourCoplanarPointsAreRigid) {
  const double corners[4][2] = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  vpMatrix L;
  for (const auto &c : corners) L.stack(pointInteraction(c[0], c[1], 1.0));
  const LinkageAnalysis a = analyseLinkage(L);
  EXPECT_EQ(a.rank, 6u);
  EXPECT_TRUE(a.free_motions.empty());
  EXPECT_EQ(a.name, "rigid");
}

TEST(Linkage, CylinderIsPrismaticRevoluteAboutItsAxis) {
  // Vertical cylinder r = 4 cm at 1 m (paper §4.1): free motions are the
  // translation along y and the rotation about the cylinder's axis (eq. 17).
  const double r = 0.04, zd = 1.0;
  vpCylinder cylinder(0, 1, 0, 0, 0, zd, r);
  cylinder.track(vpHomogeneousMatrix());
  vpFeatureLine limb1, limb2;
  vpFeatureBuilder::create(limb1, cylinder, vpCylinder::line1);
  vpFeatureBuilder::create(limb2, cylinder, vpCylinder::line2);
  vpMatrix L = limb1.interaction();
  L.stack(limb2.interaction());
  const LinkageAnalysis a = analyseLinkage(L);
  EXPECT_EQ(a.rank, 4u);
  ASSERT_EQ(a.free_motions.size(), 2u);
  expectInKernel(L, a);
  EXPECT_EQ(a.name, "cylindrical");
  EXPECT_EQ(a.paper_name, "prismatic/revolute");
  EXPECT_EQ(a.free_motions[0].description, "translation along y");
  const FreeMotion &turn = a.free_motions[1];
  EXPECT_EQ(turn.kind, FreeMotion::Kind::Rotation);
  EXPECT_NEAR(std::fabs(turn.direction[1]), 1.0, 1e-12);
  // Eq. (17): the column (α_d, 0, 0, 0, λ_ρ, 0), i.e. a rotation about the axis
  // x = 0, z = α_d/|λ_ρ| = (1 + ρ_d²)(z_d² − r²)/z_d — the cylinder's own axis
  // up to the paper's first-order terms.
  const double rho_d = -r / std::sqrt(zd * zd - r * r), lambda_rho = -zd / (zd * zd - r * r);
  EXPECT_NEAR(turn.point[0], 0.0, 1e-9);
  EXPECT_NEAR(turn.point[2], (1 + rho_d * rho_d) / std::fabs(lambda_rho), 1e-9);
  EXPECT_NEAR(turn.point[2], zd, r * r / zd);
}

TEST(Linkage, SphereIsBallAndSocketAboutItsCentre) {
  // Sphere r = 1.8 cm at 50 cm (paper §4.2): its ellipse (5 features, rank 3)
  // leaves the three rotations about the centre free (eq. 23).
  vpSphere sphere(0, 0, 0.5, 0.018);
  sphere.track(vpHomogeneousMatrix());
  vpFeatureEllipse ellipse;
  vpFeatureBuilder::create(ellipse, sphere);
  const vpMatrix L = ellipse.interaction();
  const LinkageAnalysis a = analyseLinkage(L);
  EXPECT_EQ(a.rank, 3u);
  ASSERT_EQ(a.free_motions.size(), 3u);
  expectInKernel(L, a);
  EXPECT_EQ(a.name, "ball-and-socket");
  for (const auto &m : a.free_motions) {
    EXPECT_EQ(m.kind, FreeMotion::Kind::Rotation);
    EXPECT_NEAR(m.point[2], 0.5, 1e-6) << m.description;
  }
}

TEST(Linkage, LineIsLinearRectilinear) {
  // A 3D line seen by the camera: two translations in its interpretation plane,
  // the rotation about the line and the one about the plane's normal.
  vpLine line;
  line.setWorldCoordinates(0, 1, 0, -0.05, 0, 0, 1, -1.0);
  line.track(vpHomogeneousMatrix());
  vpFeatureLine s;
  vpFeatureBuilder::create(s, line);
  const vpMatrix L = s.interaction();
  const LinkageAnalysis analysis = analyseLinkage(L);
  EXPECT_EQ(analysis.rank, 2u);
  EXPECT_EQ(analysis.free_motions.size(), 4u);
  expectInKernel(L, analysis);
  EXPECT_EQ(analysis.name, "linear rectilinear");
}

TEST(Linkage, SingleRowConstraintIsPointContact) {
  vpMatrix L(1, 6, 0.0);
  L[0][2] = 1.0;  // only vz constrained
  const LinkageAnalysis a = analyseLinkage(L);
  EXPECT_EQ(a.rank, 1u);
  EXPECT_EQ(a.free_motions.size(), 5u);
  EXPECT_EQ(a.name, "point contact");
}
