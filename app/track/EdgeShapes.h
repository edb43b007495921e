#pragma once
// The shapes automatic detection chooses from (AutoDetect.h), found once per
// frame in its Canny edges: straight lines (HoughLinesP segments merged by
// angle and distance), convex four-cornered contours, and contours fitted by
// an ellipse.

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "AutoDetect.h"

namespace primservo {

constexpr double kSeedMargin = 8.0;  ///< seeds keep this far from the border (mask size), pixels

/// Angle difference of two line normals in [0, π), and whether it wrapped (ρ then flips sign).
double angleGap(double t1, double t2, bool &wrapped);
/// Distance of the pixel (u, v) to a detected line.
double distanceToLine(const DetectedLine &l, double u, double v);
/// Distance of the pixel (u, v) to a detected edge's segment a–b: what a
/// pixel a person picks on the edge is near (the line through a short edge
/// elsewhere may pass by it).
double distanceToSegment(const DetectedLine &l, double u, double v);

/// Straight edges, by decreasing support.
std::vector<DetectedLine> findLines(const cv::Mat &edges, unsigned width, unsigned height);
/// Convex four-cornered contours, largest first.
std::vector<std::array<vpImagePoint, 4>> findQuadrilaterals(const cv::Mat &edges, unsigned width, unsigned height);
/// Closed contours fitted by an ellipse, by decreasing quality.
std::vector<DetectedEllipse> findEllipses(const cv::Mat &edges, unsigned width, unsigned height);

}  // namespace primservo
