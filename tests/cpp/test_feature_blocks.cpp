// Feature blocks: s from image measurements equals s from the geometry, and
// the depth terms recovered from the image and the known sizes give the same
// current interaction matrix as the geometry (what interaction: current uses).
#include <gtest/gtest.h>

#include "FeatureBlocks.h"
#include "Task.h"
#include "visp_ext/TaskFunction.h"

using namespace primservo;

namespace {

const vpHomogeneousMatrix cdMo_cylinder(0, 0, 1, 0, 0, 0);
const vpHomogeneousMatrix cMo_cylinder(0.07, 0.02, 1.2, vpMath::rad(6), vpMath::rad(12), vpMath::rad(10));

/// L of a block at cMo, with s set either from the image or from the pose.
vpMatrix currentInteraction(const Primitive &primitive, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo,
                            bool from_image, std::vector<double> *s = nullptr) {
  auto block = makeFeatureBlock(primitive);
  block->setDesiredFromPose(cdMo);
  if (from_image) block->setCurrentFromImage(block->projectGeometry(cMo));
  else block->setCurrentFromPose(cMo);
  if (s) *s = block->current();
  TaskFunction task;
  task.setInteractionMode(InteractionMode::Current);
  block->addTo(task);
  return task.interactionMatrix();
}

void expectSameInteraction(const Primitive &p, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo) {
  std::vector<double> s_image, s_pose;
  const vpMatrix L_image = currentInteraction(p, cdMo, cMo, true, &s_image);
  const vpMatrix L_pose = currentInteraction(p, cdMo, cMo, false, &s_pose);
  ASSERT_EQ(s_image.size(), s_pose.size());
  for (size_t i = 0; i < s_image.size(); ++i) EXPECT_NEAR(s_image[i], s_pose[i], 1e-12) << i;
  EXPECT_LT((L_image - L_pose).frobeniusNorm(), 1e-8 * L_pose.frobeniusNorm()) << primitiveTypeName(p);
}

}  // namespace

TEST(FeatureBlocks, CylinderDepthFromImageAndRadius) {
  expectSameInteraction(CylinderPrimitive{{0, 1, 0}, {0, 0, 0}, 0.04, 2.0, true, std::nullopt}, cdMo_cylinder,
                        cMo_cylinder);
}

TEST(FeatureBlocks, SphereDepthFromImageAndRadius) {
  expectSameInteraction(SpherePrimitive{{0, 0, 0}, 0.018, std::nullopt}, vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0),
                        vpHomogeneousMatrix(0.04, -0.03, 0.62, vpMath::rad(5), vpMath::rad(-8), vpMath::rad(10)));
}

TEST(FeatureBlocks, CylinderLimbsAreAlignedWithTheDesiredOnes) {
  // Whatever order and sign a measurement gives the limbs in, s is expressed
  // like s_d, so s − s_d is small near the desired pose.
  auto block = makeFeatureBlock(CylinderPrimitive{{0, -1, 0}, {0, 0, 0}, 0.04, 2.0, true, std::nullopt});
  block->setDesiredFromPose(cdMo_cylinder);
  ImageMeasurement m = block->projectGeometry(vpHomogeneousMatrix(0.001, 0, 1.0, 0, 0, 0));
  std::swap(m.lines[0], m.lines[1]);
  m.lines[0].rho = -m.lines[0].rho;
  m.lines[0].theta += M_PI;
  block->setCurrentFromImage(m);
  const auto s = block->current(), s_d = block->desired();
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(s[i], s_d[i], 2e-3) << i;
}

TEST(FeatureBlocks, StackPrefixesNamesWhenSeveralPrimitives) {
  const std::vector<Primitive> scene = {SpherePrimitive{{0, 0, 0}, 0.02, std::nullopt},
                                        SquarePrimitive{{0, 0, 0.1}, {0, 0, 1}, 0.2, std::nullopt}};
  const FeatureStack stack = makeFeatureStack(scene);
  const auto names = stack.names();
  ASSERT_EQ(names.size(), 11u);
  EXPECT_EQ(names[0], "0:xc");
  EXPECT_EQ(names[3], "1:rho1");
  EXPECT_EQ(names[10], "1:theta4");
  EXPECT_THROW(stack.split({1, 2, 3}), std::invalid_argument);
}

TEST(FeatureBlocks, DesiredFromImageNeedsTheRightCount) {
  auto block = makeFeatureBlock(EllipsePrimitive{});
  EXPECT_THROW(block->setDesiredFromImage({0, 0, 0.01}, 0.5), std::invalid_argument);
  EXPECT_NO_THROW(block->setDesiredFromImage({0, 0, 0.01, 0, 0.01}, 0.5));
  EXPECT_THROW(block->setDesiredFromPose(vpHomogeneousMatrix()), std::invalid_argument);
}
