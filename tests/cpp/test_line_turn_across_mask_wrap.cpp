// ViSP 3.5.0 picks a moving-edge site's mask by its tangent's angle taken in
// [0°, 180°): a site whose normal is turned across that wrap (a nearly
// horizontal line turning through it) takes the mask from the other end of
// the table, whose sign is the other way, and its contrast turns over; every
// site then fails ViSP's contrast test ("not enough point": Castle-simu's roof
// edge, tracked to 0.1 px, lost so). turnSiteNormal (TrackerParts.h) flips the
// site's mask sign there, as vpMeLine::updateDelta does for its own sites.

#include <gtest/gtest.h>

#include <cmath>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpMath.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeSite.h>

#include "Task.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

/// An edge through (100, 100) whose tangent is at `degrees` from the image's j axis: grey 70
/// on one side, 170 on the other.
vpImage<unsigned char> edge(double degrees) {
  vpImage<unsigned char> I(200, 200);
  const double c = std::cos(vpMath::rad(degrees)), s = std::sin(vpMath::rad(degrees));
  for (unsigned i = 0; i < 200; ++i)
    for (unsigned j = 0; j < 200; ++j) {
      const double across = (i + 0.5 - 100) * c - (j + 0.5 - 100) * s;
      I[i][j] = static_cast<unsigned char>(std::lround(70 + 100 * std::clamp(across + 0.5, 0.0, 1.0)));
    }
  return I;
}

/// A site at the centre whose normal is that of an edge at `degrees`: alpha is the normal's
/// angle, (di, dj) = (sin alpha, cos alpha).
vpMeSite siteOn(double degrees) {
  vpMeSite site;
  site.init(100, 100, vpMath::rad(degrees) + M_PI / 2, 0, 1);
  return site;
}

vpMe me() {
  vpMe m;
  configureMe(m, TrackerSpec{}, 5);
  return m;
}

TEST(MaskAngle, IsTheTangentsModulo180) {
  EXPECT_EQ(maskAngleDeg(vpMath::rad(93)), 3);    // a normal at 93°: its tangent at 183°, 3°
  EXPECT_EQ(maskAngleDeg(vpMath::rad(87)), 177);  // at 87°: the other end of the table
  EXPECT_EQ(maskAngleDeg(vpMath::rad(-3)), 87);
  EXPECT_EQ(maskAngleDeg(vpMath::rad(3)), 93);
  EXPECT_EQ(maskAngleDeg(M_PI / 2), 0);
  EXPECT_EQ(maskAngleDeg(-M_PI / 2), 0);
}

// A site turned by 6° with the edge keeps the sign of its contrast, across the wrap or not.
class TurnSiteNormal : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(TurnSiteNormal, KeepsTheContrastsSign) {
  const auto [from, to] = GetParam();
  const vpMe settings = me();
  vpMeSite site = siteOn(from);
  const double before = site.convolution(edge(from), &settings);
  ASSERT_GT(std::fabs(before), 1000) << "the site does not see the edge at " << from << " deg";
  turnSiteNormal(site, vpMath::rad(to - from));
  const double after = site.convolution(edge(to), &settings);
  EXPECT_GT(before * after, 0) << from << " -> " << to << " deg: contrast " << before << " -> " << after;
  EXPECT_NEAR(after / before, 1.0, 0.15);
}

INSTANTIATE_TEST_SUITE_P(NearlyAlongJ, TurnSiteNormal,
                         ::testing::Values(std::make_pair(3.0, -3.0), std::make_pair(-3.0, 3.0),
                                           std::make_pair(2.0, 8.0), std::make_pair(-8.0, -2.0),
                                           std::make_pair(87.0, 93.0), std::make_pair(40.0, 46.0)));

}  // namespace
}  // namespace primservo
