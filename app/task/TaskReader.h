#pragma once
// Reads typed, range-checked values out of one YAML map of a task file,
// naming the key path ("scene[0].radius") in every error. Every number it
// returns is finite and inside the range the README documents for its key.

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "Scene.h"
#include "Task.h"

namespace primservo {

/// A closed or half-open interval of allowed values, for messages and checks.
struct Range {
  double min, max;
  bool min_open = false;  ///< (min, ...: min itself is excluded
  bool contains(double x) const { return std::isfinite(x) && (min_open ? x > min : x >= min) && x <= max; }
  std::string text() const;  ///< "(0, 100]"
  static Range positive(double max) { return {0.0, max, true}; }
  static Range symmetric(double bound) { return {-bound, bound}; }
};

/// Coordinates of the scene and poses, metres: a km is already far beyond a camera's reach.
inline const Range kCoordinateRange = Range::symmetric(1e3);

class Reader {
 public:
  Reader(const YAML::Node &node, std::string path, const std::string &source)
      : node_(node), path_(std::move(path)), source_(source) {}

  const std::string &path() const { return path_; }
  std::string keyPath(const std::string &key) const;
  [[noreturn]] void fail(const std::string &key, const std::string &message) const;

  bool has(const std::string &key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }
  /// Rejects keys outside `allowed`, to catch typos.
  void onlyKeys(const std::set<std::string> &allowed) const;

  std::string text(const std::string &key) const;
  std::string text(const std::string &key, const std::string &fallback) const;
  bool flag(const std::string &key, bool fallback) const;

  /// A finite number in `range` (required, or `fallback` when absent).
  double number(const std::string &key, const Range &range) const;
  double number(const std::string &key, double fallback, const Range &range) const;
  /// A whole number in [min, max]: a fraction would be truncated, a huge one would not fit.
  long whole(const std::string &key, long fallback, long min, long max) const;
  long whole(const std::string &key, long min, long max) const;
  /// A list of `size` finite numbers, each in `range`.
  std::vector<double> vector(const std::string &key, size_t size, const Range &range) const;
  /// A list of at most `max_size` finite numbers, each in `range`.
  std::vector<double> list(const std::string &key, size_t max_size, const Range &range) const;
  /// A list of rows of `columns` finite numbers in `range` (W, init points).
  std::vector<std::vector<double>> rows(const std::string &key, size_t columns, size_t max_rows,
                                        const Range &range) const;
  Vec3 unitVector(const std::string &key) const;
  Vec3 point(const std::string &key) const;

  Reader child(const std::string &key) const { return Reader(node_[key], keyPath(key), source_); }
  const YAML::Node &node() const { return node_; }

 private:
  double scalarNumber(const YAML::Node &node, const std::string &key) const;

  YAML::Node node_;
  std::string path_;
  const std::string &source_;
};

}  // namespace primservo
