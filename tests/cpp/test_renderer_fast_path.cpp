// The renderer's fast paths: silhouette pixels from the edge lines in closed
// form (no supersampling on the shipped scenes), the plain-background path
// equal to the general one pixel for pixel, and the noise's statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <visp3/core/vpMath.h>

#include "Renderer.h"

namespace primservo {
namespace {

constexpr unsigned kWidth = 640, kHeight = 480;

vpCameraParameters testCamera() { return vpCameraParameters(800, 800, 320, 240); }

vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  return vpHomogeneousMatrix(tx, ty, tz, vpMath::rad(rx), vpMath::rad(ry), vpMath::rad(rz));
}

bool sameImage(const vpImage<unsigned char> &a, const vpImage<unsigned char> &b) {
  return a.getSize() == b.getSize() && std::equal(a.bitmap, a.bitmap + a.getSize(), b.bitmap);
}

CylinderPrimitive shippedCylinder() {
  CylinderPrimitive c;
  c.radius = 0.04;
  c.length = 2.0;
  return c;
}

TEST(RendererFastPath, ShippedScenesNeedNoSupersampling) {
  SpherePrimitive sphere;
  sphere.radius = 0.018;
  SquarePrimitive square;
  square.side = 0.2;
  struct Case {
    Primitive primitive;
    vpHomogeneousMatrix cMo;
  };
  for (const Case &c : {Case{shippedCylinder(), pose(0.06, 0.02, 1.25, 6, 12, 10)}, Case{shippedCylinder(), pose(0, 0, 1, 0, 0, 0)},
                        Case{sphere, pose(0.04, -0.03, 0.62, 5, -8, 10)}, Case{square, pose(0.05, -0.03, 1.0, 8, -6, 35)}}) {
    Renderer renderer({c.primitive}, testCamera(), kWidth, kHeight, {});
    vpImage<unsigned char> I;
    renderer.render(c.cMo, I);
    EXPECT_EQ(renderer.supersampledPixels(), 0u) << primitiveTypeName(c.primitive);
  }
}

TEST(RendererFastPath, OcclusionFallsBackToSupersampling) {
  SpherePrimitive sphere;  // in front of the cylinder, overlapping its limb
  sphere.center = {0.04, 0.0, -0.3};
  sphere.radius = 0.03;
  // The scene built element by element: GCC 12 warns (-Wmaybe-uninitialized,
  // a false positive) on a braced list of these variants.
  std::vector<Primitive> scene;
  scene.emplace_back(shippedCylinder());
  scene.emplace_back(sphere);
  Renderer renderer(scene, testCamera(), kWidth, kHeight, {});
  vpImage<unsigned char> I;
  renderer.render(pose(0, 0, 1, 0, 0, 0), I);
  // The sphere's contour over the cylinder (two surfaces, not one against the
  // background) is supersampled; its contour against the background is not.
  const double contour_px = 2 * M_PI * 800 * sphere.radius / 0.7;
  EXPECT_GT(renderer.supersampledPixels(), 0u);
  EXPECT_LT(renderer.supersampledPixels(), contour_px);
}

TEST(RendererFastPath, PlainBackgroundPathEqualsTheGeneralOnePixelForPixel) {
  // A light gradient far below a grey level sends the renderer down its general
  // path (full float frame) without changing any pixel: both must agree, noise included.
  RenderSettings plain;
  plain.noise_sigma = 2.0;
  plain.seed = 11;
  RenderSettings general = plain;
  general.light_gradient = 1e-9;
  SpherePrimitive sphere;
  sphere.center = {-0.05, 0.02, 0.1};
  sphere.radius = 0.03;
  const std::vector<Primitive> scene{shippedCylinder(), sphere};
  Renderer a(scene, testCamera(), kWidth, kHeight, plain), b(scene, testCamera(), kWidth, kHeight, general);
  for (int frame = 0; frame < 3; ++frame) {
    const vpHomogeneousMatrix cMo = pose(0.01 * frame, 0.02, 1.0, 3, 5 * frame, 10);
    vpImage<unsigned char> I, J;
    a.render(cMo, I);
    b.render(cMo, J);
    EXPECT_TRUE(sameImage(I, J)) << "frame " << frame;
  }
}

TEST(RendererFastPath, SameSeedSameFramesOnThePlainPath) {
  RenderSettings settings;
  settings.noise_sigma = 2.0;
  settings.seed = 5;
  Renderer a({shippedCylinder()}, testCamera(), kWidth, kHeight, settings);
  Renderer b({shippedCylinder()}, testCamera(), kWidth, kHeight, settings);
  vpImage<unsigned char> a1, a2, b1, b2;
  a.render(pose(0, 0, 1, 0, 0, 0), a1), a.render(pose(0, 0, 1, 0, 0, 0), a2);
  b.render(pose(0, 0, 1, 0, 0, 0), b1), b.render(pose(0, 0, 1, 0, 0, 0), b2);
  EXPECT_TRUE(sameImage(a1, b1));
  EXPECT_TRUE(sameImage(a2, b2));
  EXPECT_FALSE(sameImage(a1, a2));
}

TEST(RendererFastPath, NoiseIsGaussianWithTheSetSigmaAndUncorrelated) {
  RenderSettings settings;
  settings.noise_sigma = 2.0;
  Renderer renderer({}, testCamera(), kWidth, kHeight, settings);
  vpImage<unsigned char> I;
  renderer.render(pose(0, 0, 1, 0, 0, 0), I);
  double sum = 0, sum2 = 0, lag = 0, within = 0;
  const std::size_t n = I.getSize();
  for (std::size_t k = 0; k < n; ++k) {
    const double e = I.bitmap[k] - 60.0;
    sum += e, sum2 += e * e;
    if (k + 1 < n) lag += e * (I.bitmap[k + 1] - 60.0);
    within += std::fabs(e) <= 2;  // |x| <= 2 rounds from |x| < 2.5: P = erf(2.5 / (2 sqrt 2)) = 0.7887
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  // Rounding to whole grey levels adds 1/12 to the variance.
  EXPECT_NEAR(std::sqrt(variance), std::sqrt(4.0 + 1.0 / 12), 0.03 * 2.0);
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_LT(std::fabs(lag / n / variance), 0.01) << "neighbouring pixels must draw independent noise";
  EXPECT_NEAR(within / n, 0.7887, 0.01);
}

}  // namespace
}  // namespace primservo
