// The edge template (app/track/EdgeTemplate.cpp) and the line's stacked
// profiles (app/track/LineProfiles.cpp): a shaded limb learnt sharp is found
// again, shifted and motion-blurred, where the local sub-pixel rule is pulled
// a pixel inside it; the opposite contrast is refused; a line a few pixels and
// a degree off its edge is brought onto it, with noise.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "EdgeTemplate.h"
#include "LineProfiles.h"
#include "SubpixelEdges.h"

namespace primservo {
namespace {

/// A limb at t = 0: background 90 outside (t < 0), the object inside from
/// 104, brightening as the square root of the distance to the limb (a
/// Lambertian cylinder's shading near its limb) to 175 at 12 px.
double limb(double t) { return t < 0 ? 90.0 : 104.0 + 71.0 * std::sqrt(std::min(t, 12.0) / 12.0); }

/// The limb at t − shift, box-blurred over `blur` px (motion blur), by numerical integration.
double blurredLimb(double t, double shift, double blur) {
  if (blur <= 0) return limb(t - shift);
  const int n = 400;
  double sum = 0;
  for (int k = 0; k < n; ++k) sum += limb(t - shift - blur / 2 + blur * (k + 0.5) / n);
  return sum / n;
}

EdgeTemplate sharpLimbTemplate() {
  std::vector<double> profile(2 * EdgeTemplate::kHalfWidth * EdgeTemplate::kPerPixel + 1);
  for (size_t k = 0; k < profile.size(); ++k)
    profile[k] = blurredLimb((static_cast<double>(k) - EdgeTemplate::kHalfWidth * EdgeTemplate::kPerPixel) /
                                 EdgeTemplate::kPerPixel,
                             0, 0.5);  // the lens: half a pixel
  return EdgeTemplate(profile);
}

TEST(EdgeTemplate, FindsAShiftedMotionBlurredLimbItsBlurAndIgnoresGainAndLevel) {
  const EdgeTemplate edge = sharpLimbTemplate();
  const int half = 10;
  for (const double blur : {0.0, 3.0, 6.0, 9.0}) {
    for (const double shift : {-1.3, 0.4, 2.2}) {
      std::vector<double> profile(2 * half + 1);
      // Another exposure and lighting: 0.85 × the sharp profile + 12.
      for (int k = 0; k < 2 * half + 1; ++k) profile[k] = 12 + 0.85 * blurredLimb(k - half, shift, blur + 0.5);
      const auto match = edge.match(profile.data(), half, 3.0);
      ASSERT_TRUE(match) << blur << " " << shift;
      EXPECT_NEAR(match->offset, shift, 0.06) << blur << " " << shift;
      EXPECT_NEAR(match->blur, blur, 0.75) << blur << " " << shift;
      EXPECT_LT(match->rms, 0.5) << blur << " " << shift;
    }
  }
}

TEST(EdgeTemplate, ABlurBoundIsHonouredAndItsBoundKept) {
  // The caller's bound on the blur (the line's motion since the frame before:
  // motion blur is no longer) limits the blurs tried, and a best fit at that
  // bound is a match, not a search at its limit. On the real tube
  // (ViSP-images/mbt/cube) an unbounded match explained a sleeve against a
  // still limb as 6 px of blur and put it 2.9 px off (test_footage_tracking.py).
  const EdgeTemplate edge = sharpLimbTemplate();
  const int half = 10;
  std::vector<double> profile(2 * half + 1);
  for (int k = 0; k < 2 * half + 1; ++k) profile[k] = blurredLimb(k - half, 0.7, 6.5);
  const auto free = edge.match(profile.data(), half, 3.0);
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->blur, 6.0, 0.75);
  for (const double bound : {1.0, 2.5, 4.0}) {
    const auto bounded = edge.match(profile.data(), half, 3.0, bound);
    ASSERT_TRUE(bounded) << bound;
    EXPECT_LE(bounded->blur, bound + 1e-9);
    EXPECT_GT(bounded->rms, free->rms) << bound;  // the true blur fits better
  }
  // No bound below the table's: as before.
  const auto same = edge.match(profile.data(), half, 3.0, EdgeTemplate::kMaxBlurPx);
  ASSERT_TRUE(same);
  EXPECT_EQ(same->offset, free->offset);
  EXPECT_EQ(same->blur, free->blur);
}

TEST(EdgeTemplate, RefusesTheOppositeContrastAndAnEdgeBeyondReach) {
  const EdgeTemplate edge = sharpLimbTemplate();
  const int half = 10;
  std::vector<double> mirrored(2 * half + 1), far(2 * half + 1);
  for (int k = 0; k < 2 * half + 1; ++k) {
    mirrored[k] = 255 - blurredLimb(k - half, 0, 0.5);  // dark inside: another edge
    far[k] = blurredLimb(k - half, 6.0, 0.5);           // 6 px away, reach 3
  }
  EXPECT_FALSE(edge.match(mirrored.data(), half, 3.0));
  EXPECT_FALSE(edge.match(far.data(), half, 3.0));
}

/// A vertical limb at u = position (inside to the right), motion-blurred
/// horizontally over `blur` px, with Gaussian noise.
vpImage<unsigned char> limbImage(double position, double blur, double sigma, unsigned seed) {
  vpImage<unsigned char> I(120, 96);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  for (unsigned j = 0; j < I.getWidth(); ++j) {
    const double grey = blurredLimb(j, position, blur + 0.5);
    for (unsigned i = 0; i < I.getHeight(); ++i)
      I[i][j] = static_cast<unsigned char>(std::clamp(std::lround(grey + (sigma > 0 ? noise(rng) : 0)), 0L, 255L));
  }
  return I;
}

// Unit camera: normalised coordinates are pixels (ρ in pixels from the image origin).
const vpCameraParameters kPixels(1, 1, 0, 0);

/// Sites every 5 px along the line u = u0 + (v − 60)·tan(tilt).
std::vector<vpImagePoint> sitesAlong(double u0, double tilt) {
  std::vector<vpImagePoint> sites;
  for (double v = 10; v <= 110; v += 5) {
    vpImagePoint p;
    p.set_uv(u0 + (v - 60) * std::tan(tilt), v);
    sites.push_back(p);
  }
  return sites;
}

ImageLine lineThrough(double u0, double tilt) {
  // x cos θ + y sin θ = ρ through (u0, 60) with direction (sin tilt, cos tilt).
  ImageLine l;
  l.theta = -tilt;
  l.rho = u0 * std::cos(l.theta) + 60 * std::sin(l.theta);
  return l;
}

TEST(LineProfiles, ABlurredLimbIsPlacedByItsSharpTemplateWhereTheLocalRuleIsAPixelInside) {
  // Learnt on a sharp frame from the line itself. The template is centred
  // where the local rule places the sharp limb: on this profile (a steep
  // concave rise sampled at whole pixels) 0.28 px inside, and the match
  // carries that into the blurred frame, no more.
  const double sharp_at = 40.0;
  const auto sharp = limbImage(sharp_at, 0, 0, 1);
  const auto sharp_local = refineEdgePoint(sharp, vpImagePoint(60, 40), 1, 0);
  ASSERT_TRUE(sharp_local);
  const double centring = sharp_local->get_u() - sharp_at;
  EXPECT_NEAR(centring, 0.28, 0.05);
  const auto learnt = learnEdgeTemplate(sharp, kPixels, lineThrough(sharp_at, 0), sitesAlong(sharp_at, 0));
  ASSERT_TRUE(learnt);
  for (const unsigned seed : {2u, 3u, 4u}) {
    // 6 px of motion blur, noise 3, the limb at 47.3; the sites' line 1.5 px inside and tilted by 1°.
    const double at = 47.3, tilt = 1.0 * M_PI / 180;
    const auto I = limbImage(at, 6.0, 3.0, seed);
    const auto matched = matchEdgeTemplate(I, kPixels, lineThrough(at + 1.5, tilt), sitesAlong(at + 1.5, tilt), *learnt);
    ASSERT_TRUE(matched) << seed;
    // The line u = at: θ = 0 (or π), ρ = ±at.
    const double rho = matched->line.rho * (std::cos(matched->line.theta) > 0 ? 1 : -1);
    const double angle = std::remainder(matched->line.theta, M_PI) * 180 / M_PI;
    EXPECT_NEAR(rho, at + centring, 0.1) << seed;
    EXPECT_NEAR(angle, 0.0, 0.1) << seed;
    EXPECT_NEAR(matched->blur, 6.0, 1.0) << seed;
  }
  // Why: without noise the per-site rule on the same blurred limb is farther inside it.
  const auto I = limbImage(47.3, 6.0, 0, 1);
  const auto local = refineEdgePoint(I, vpImagePoint(60, 48), 1, 0);
  ASSERT_TRUE(local);
  EXPECT_GT(local->get_u() - 47.3, centring + 0.3);
}

TEST(LineProfiles, NothingIsLearntOrMatchedFromTooFewSitesOrWhereTheProfilesLeaveTheImage) {
  const auto I = limbImage(40, 0, 0, 1);
  auto few = sitesAlong(40, 0);
  few.resize(3);
  EXPECT_FALSE(learnEdgeTemplate(I, kPixels, lineThrough(40, 0), few));
  // A line 5 px from the border: every profile (±24 px) leaves the image.
  const auto border = limbImage(5, 0, 0, 1);
  EXPECT_FALSE(learnEdgeTemplate(border, kPixels, lineThrough(5, 0), sitesAlong(5, 0)));
  const auto learnt = learnEdgeTemplate(I, kPixels, lineThrough(40, 0), sitesAlong(40, 0));
  ASSERT_TRUE(learnt);
  EXPECT_FALSE(matchEdgeTemplate(I, kPixels, lineThrough(40, 0), few, *learnt));
}

}  // namespace
}  // namespace primservo

namespace primservo {
namespace {

TEST(LineProfiles, AGreyStepAcrossALineHasItsSignItsSizeAndAnErrorThatFollowsTheNoise) {
  // A vertical step at u = 100: 80 grey on the left, 120 on the right; the
  // line u = 100 (θ = 0, its normal pointing to +u) over rows 20-180.
  const vpCameraParameters cam(1, 1, 0, 0);  // normalised coordinates are pixels
  auto image = [](double sigma, unsigned seed) {
    vpImage<unsigned char> I(200, 200);
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0, sigma);
    for (unsigned i = 0; i < 200; ++i)
      for (unsigned j = 0; j < 200; ++j)
        I[i][j] = static_cast<unsigned char>(std::clamp(std::lround((j < 100 ? 80 : 120) + noise(rng)), 0L, 255L));
    return I;
  };
  vpImagePoint top, bottom;
  top.set_uv(100, 20);
  bottom.set_uv(100, 180);
  const auto clean = greyStepAcross(image(0, 1), cam, ImageLine{99.5, 0}, top, bottom);
  ASSERT_TRUE(clean);
  EXPECT_NEAR(clean->mean, 40, 1e-9);  // every sample 1-3 px beyond the step on its side
  EXPECT_NEAR(clean->error, 0, 1e-9);
  const auto turned = greyStepAcross(image(0, 1), cam, ImageLine{-99.5, M_PI}, top, bottom);
  EXPECT_NEAR(turned->mean, -40, 1e-9);  // the other normal: the other sign
  const auto noisy = greyStepAcross(image(15, 2), cam, ImageLine{99.5, 0}, top, bottom);
  ASSERT_TRUE(noisy);
  // 161 profiles; a profile's step has σ = 15 √(2/3) ≈ 12.2; the error counts one profile in three.
  EXPECT_NEAR(noisy->mean, 40, 3 * noisy->error);
  EXPECT_NEAR(noisy->error, 15 * std::sqrt(2.0 / 3) / std::sqrt(161 / 3), 0.3);
  // A segment whose profiles leave the image: nothing.
  vpImagePoint outside_a, outside_b;
  outside_a.set_uv(199, 20);
  outside_b.set_uv(199, 180);
  EXPECT_FALSE(greyStepAcross(image(0, 1), cam, ImageLine{199, 0}, outside_a, outside_b));
}

}  // namespace
}  // namespace primservo
