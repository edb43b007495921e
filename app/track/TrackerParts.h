#pragma once
// What the line and the ellipse trackers share: ViSP's vpMe settings, the
// drawing of sites, and the limits that judge a fit. Internal to the trackers.

#include <list>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColor.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeSite.h>

#include "Task.h"
#include "Tracking.h"

namespace primservo {

constexpr double kBorderMargin = 8.0;     ///< pixels kept free along the image border for the masks
constexpr double kSegmentShrink = 0.12;   ///< fraction dropped at both ends of a seed segment
constexpr unsigned kMinSites = 6;         ///< below this no fit is trusted, whatever the extent
constexpr double kReplacePx = 5.0;        ///< a prediction this far from the edges moves them first
constexpr double kMinVisibleLinePx = 20;  ///< a shorter visible line is out of view

void configureMe(vpMe &me, const TrackerSpec &s, double sample_step);
inline std::string what(const vpException &e) { return e.getStringMessage(); }
void drawSites(vpImage<vpRGBa> &I, const std::list<vpMeSite> &sites);
/// Median of the values (0 for none): the typical fit residual, robust to a few stray sites.
double median(std::vector<double> values);
/// median() without the copy: reorders `values`.
double medianInPlace(std::vector<double> &values);

/// The vpMe range for one search, restored when the search is over.
class RangeFor {
 public:
  RangeFor(vpMe &me, unsigned range) : me_(me), saved_(me.getRange()) { me_.setRange(range); }
  ~RangeFor() { me_.setRange(saved_); }

 private:
  vpMe &me_;
  unsigned saved_;
};

std::unique_ptr<PrimitiveTracker> makeLinesTracker(size_t count, const TrackerSpec &settings,
                                                   const vpCameraParameters &cam);
std::unique_ptr<PrimitiveTracker> makeEllipseTracker(const TrackerSpec &settings, const vpCameraParameters &cam);

}  // namespace primservo
