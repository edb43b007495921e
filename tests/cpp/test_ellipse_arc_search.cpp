// The polarity of app/track/EllipseArcSearch.cpp: which side of a contour is
// the brighter, and a site-by-site search that holds to it. ViSP's own search
// (vpMeSite, no contrast memory) takes the strongest edge in its range of
// either sign: beside a small white dot, the border of a bright board.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/me/vpMe.h>

#include "EllipseArcSearch.h"

namespace primservo {
namespace {

constexpr double kDotU = 40, kDotV = 50, kDotRadius = 7;
constexpr double kBoardU = 60;  // a bright board from here to the right

/// Background 40, a white dot (220) and a brighter board (255), anti-aliased by 4×4 supersampling.
vpImage<unsigned char> dotBesideABoard(bool inverted = false) {
  vpImage<unsigned char> I(100, 120);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      double sum = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double u = j + (b + 0.5) / 4 - 0.5, v = i + (a + 0.5) / 4 - 0.5;
          sum += u >= kBoardU ? 255 : std::hypot(u - kDotU, v - kDotV) <= kDotRadius ? 220 : 40;
        }
      const double value = sum / 16;
      I[i][j] = static_cast<unsigned char>(std::lround(inverted ? 255 - value : value));
    }
  return I;
}

/// Samples of a circle about the dot, radius r, centre shifted by du, with outward normals.
std::vector<ArcSample> circle(double r, double du = 0, int count = 36) {
  std::vector<ArcSample> samples;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * M_PI * k / count;
    ArcSample s;
    s.point.set_uv(kDotU + du + r * std::cos(t), kDotV + r * std::sin(t));
    s.nu = std::cos(t), s.nv = std::sin(t);
    samples.push_back(s);
  }
  return samples;
}

vpMe searchSettings(unsigned range) {
  vpMe me;
  me.setRange(range);
  me.setThreshold(10000);
  me.setMaskSize(5);
  me.setMaskNumber(180);
  return me;
}

size_t edgesNearTheBoard(const ArcEdges &found) {
  size_t count = 0;
  for (const auto &e : found.edges) count += std::fabs(e.get_u() - kBoardU + 0.5) < 3;
  return count;
}

TEST(EllipseArcSearch, PolarityIsWhichSideIsBrighter) {
  EXPECT_EQ(contourPolarity(dotBesideABoard(), circle(kDotRadius)), 1);
  EXPECT_EQ(contourPolarity(dotBesideABoard(true), circle(kDotRadius)), -1);
  vpImage<unsigned char> flat(100, 120, 90);
  EXPECT_EQ(contourPolarity(flat, circle(kDotRadius)), 0);
}

TEST(EllipseArcSearch, ASearchThatHoldsToThePolarityDoesNotTakeTheBoardsBorder) {
  const vpImage<unsigned char> I = dotBesideABoard();
  const vpMe me = searchSettings(15);
  // The prediction 4 px right of the dot: its right side's search reaches the board.
  const auto samples = circle(kDotRadius, 4);
  const ArcEdges any = searchArc(I, me, samples, 4, 0);
  const ArcEdges held = searchArc(I, me, samples, 4, 1);
  EXPECT_GT(edgesNearTheBoard(any), 0u) << "the test must put the board within ViSP's reach";
  EXPECT_EQ(edgesNearTheBoard(held), 0u);
  // What is kept is the dot's contour.
  ASSERT_GE(held.edges.size(), 12u);
  for (const auto &e : held.edges) EXPECT_NEAR(std::hypot(e.get_u() - kDotU, e.get_v() - kDotV), kDotRadius, 1.0);
}

TEST(EllipseArcSearch, DenseEdgesHoldToThePolarityToo) {
  const vpImage<unsigned char> I = dotBesideABoard();
  // A circle 3 px larger than the dot and 8 px right of it: on its right side the reach of 5 px
  // covers the board's border (and not the dot).
  std::vector<ArcSample> samples = circle(kDotRadius + 3, 8);
  const auto any = edgesAlongNormals(I, samples, 5, 2, 0), held = edgesAlongNormals(I, samples, 5, 2, 1);
  auto nearBoard = [](const std::vector<vpImagePoint> &edges) {
    size_t n = 0;
    for (const auto &e : edges) n += std::fabs(e.get_u() - kBoardU + 0.5) < 3;
    return n;
  };
  EXPECT_GT(nearBoard(any), 0u);
  EXPECT_EQ(nearBoard(held), 0u);
}

}  // namespace
}  // namespace primservo
