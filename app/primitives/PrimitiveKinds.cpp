// The table from a Primitive to its kind, and what a kind does by default.

#include <array>
#include <stdexcept>

#include "AutoDetect.h"
#include "PrimitiveKind.h"

namespace primservo {
namespace {

/// Every kind, in the order of the Primitive variant.
std::array<const PrimitiveKind *, 6> allKinds() {
  return {&cylinderKind(), &sphereKind(), &squareKind(), &lineKind(), &pointKind(), &ellipseKind()};
}

/// "a, b or c" of the kinds that pass `accepted`.
template <class Accepted> std::string namesInWords(Accepted accepted) {
  std::vector<std::string> names;
  for (const PrimitiveKind *kind : allKinds())
    if (accepted(*kind)) names.push_back(kind->name());
  std::string words;
  for (size_t k = 0; k < names.size(); ++k)
    words += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return words;
}

}  // namespace

const PrimitiveKind &kindOf(const Primitive &primitive) {
  struct Table {
    const PrimitiveKind &operator()(const CylinderPrimitive &) const { return cylinderKind(); }
    const PrimitiveKind &operator()(const SpherePrimitive &) const { return sphereKind(); }
    const PrimitiveKind &operator()(const SquarePrimitive &) const { return squareKind(); }
    const PrimitiveKind &operator()(const LinePrimitive &) const { return lineKind(); }
    const PrimitiveKind &operator()(const PointPrimitive &) const { return pointKind(); }
    const PrimitiveKind &operator()(const EllipsePrimitive &) const { return ellipseKind(); }
  };
  return std::visit(Table{}, primitive);
}

std::string simulatedKindNames() {
  return namesInWords([](const PrimitiveKind &kind) { return kind.simulated(); });
}

std::string trackedKindNames() {
  return namesInWords([](const PrimitiveKind &kind) { return kind.tracked(); });
}

void PrimitiveKind::checkSimulated(const Primitive &, const std::string &source, const std::string &key) const {
  if (!simulated())
    throw ConfigError(source, key + ".type",
                      name() + " cannot be rendered and tracked in simulate (use " + simulatedKindNames() + ")");
}

std::unique_ptr<PrimitiveTracker> PrimitiveKind::tracker(const TrackerSpec &, const vpCameraParameters &) const {
  throw std::invalid_argument(name() + " primitives have no tracker");
}

TrackerSeed PrimitiveKind::seedFromGeometry(const Primitive &, const vpHomogeneousMatrix &, const vpCameraParameters &,
                                            unsigned, unsigned) const {
  throw std::invalid_argument(name() + " primitives cannot be tracked in simulate");
}

TrackerSeed PrimitiveKind::seedFromPoints(const std::vector<vpImagePoint> &points) const {
  TrackerSeed seed;
  seed.ellipse_points = points;
  return seed;
}

TrackerSeed PrimitiveKind::detect(Detector &, const DetectionHint &, std::string &, nlohmann::json &) const {
  throw DetectionFailed(name() + " primitives cannot be detected automatically");
}

}  // namespace primservo
