#pragma once
// What the features of several kinds share: size checks, a vpLine from a
// point and a direction, the rates of tracked lines, and the block of a set
// of 3D lines seen as image lines (ρ, θ, paper eq. 4's line): a line, or the
// four edges of a square.

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpLine.h>
#include <visp3/visual_features/vpFeatureLine.h>

#include "FeatureBlocks.h"
#include "ImageMeasurement.h"
#include "Scene.h"

namespace primservo {

/// Throws std::invalid_argument unless `values` holds `n` desired features of `what`.
void expectSize(const std::vector<double> &values, size_t n, const char *what);
/// Throws std::invalid_argument unless the measurement holds `n` lines.
void expectLines(const ImageMeasurement &m, size_t n, const char *what);

/// A 3D line as the intersection of two planes, as vpLine wants it: the
/// planes through the line with normals orthogonal to its direction, the
/// first one `preferred_normal` when given.
vpLine makeLine(const Vec3 &point, const Vec3 &direction, const Vec3 *preferred_normal = nullptr);

/// The rate of each measured line in its own representation (ρ, θ), from the
/// feature line that stands for the same image line — as it is, or as
/// (−ρ, θ ± π) after the alignment with s_d.
std::vector<double> lineMeasurementRates(const ImageMeasurement &m, std::vector<vpFeatureLine *> features,
                                         const vpColVector &v);

/// The block of 3D `lines` (two features each, `names`), each aligned with
/// its desired line; `geometry` off for a line known only in the image.
std::unique_ptr<FeatureBlock> makeLinesBlock(std::vector<vpLine> lines, std::vector<std::string> names, bool geometry);

}  // namespace primservo
