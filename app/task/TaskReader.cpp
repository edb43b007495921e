#include "TaskReader.h"

#include <cstdio>

namespace primservo {
namespace {

std::string shortNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

}  // namespace

std::string Range::text() const {
  return std::string(min_open ? "(" : "[") + shortNumber(min) + ", " + shortNumber(max) + "]";
}

std::string Reader::keyPath(const std::string &key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

void Reader::fail(const std::string &key, const std::string &message) const {
  throw ConfigError(source_, keyPath(key), message);
}

void Reader::onlyKeys(const std::set<std::string> &allowed) const {
  if (!node_.IsMap()) throw ConfigError(source_, path_, "expected a map of keys");
  for (const auto &entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto &a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key, "unknown key (expected one of: " + list + ")");
    }
  }
}

std::string Reader::text(const std::string &key) const {
  if (!has(key)) fail(key, "missing key");
  if (!node_[key].IsScalar()) fail(key, "wrong type (expected a string)");
  return node_[key].Scalar();
}

std::string Reader::text(const std::string &key, const std::string &fallback) const {
  return has(key) ? text(key) : fallback;
}

bool Reader::flag(const std::string &key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception &) {
    fail(key, "wrong type (expected true or false)");
  }
}

double Reader::scalarNumber(const YAML::Node &node, const std::string &key) const {
  if (!node.IsScalar()) fail(key, "wrong type (expected a number)");
  try {
    return node.as<double>();
  } catch (const YAML::Exception &) {
    fail(key, "wrong type (expected a number, got '" + node.Scalar() + "')");
  }
}

double Reader::number(const std::string &key, const Range &range) const {
  if (!has(key)) fail(key, "missing key");
  const double value = scalarNumber(node_[key], key);
  if (!std::isfinite(value)) fail(key, "must be a finite number (got " + node_[key].Scalar() + ")");
  if (!range.contains(value))
    fail(key, std::string(value <= 0 && range.min >= 0 && (range.min > 0 || range.min_open) ? "must be positive, in "
                                                                                           : "must be in ") +
                  range.text() + " (got " + node_[key].Scalar() + ")");
  return value;
}

double Reader::number(const std::string &key, double fallback, const Range &range) const {
  return has(key) ? number(key, range) : fallback;
}

long Reader::whole(const std::string &key, long min, long max) const {
  if (!has(key)) fail(key, "missing key");
  const double value = scalarNumber(node_[key], key);
  if (!(value >= double(min) && value <= double(max) && std::floor(value) == value))
    fail(key, "expected a whole number from " + std::to_string(min) + " to " + std::to_string(max) + " (got " +
                  node_[key].Scalar() + ")");
  return static_cast<long>(value);
}

long Reader::whole(const std::string &key, long fallback, long min, long max) const {
  return has(key) ? whole(key, min, max) : fallback;
}

std::vector<double> Reader::list(const std::string &key, size_t max_size, const Range &range) const {
  if (!has(key)) fail(key, "missing key");
  const YAML::Node &node = node_[key];
  if (!node.IsSequence()) fail(key, "wrong type (expected a list of numbers)");
  if (node.size() > max_size) fail(key, "expected at most " + std::to_string(max_size) + " numbers, got " +
                                            std::to_string(node.size()));
  std::vector<double> values;
  for (size_t i = 0; i < node.size(); ++i) {
    const double x = scalarNumber(node[i], key);
    if (!std::isfinite(x)) fail(key, "expected finite numbers (got " + node[i].Scalar() + ")");
    if (!range.contains(x)) fail(key, "each number must be in " + range.text() + " (got " + node[i].Scalar() + ")");
    values.push_back(x);
  }
  return values;
}

std::vector<double> Reader::vector(const std::string &key, size_t size, const Range &range) const {
  if (!has(key)) fail(key, "missing key");
  if (!node_[key].IsSequence() || node_[key].size() != size)
    fail(key, "expected " + std::to_string(size) + " numbers, got " +
                  (node_[key].IsSequence() ? std::to_string(node_[key].size()) : std::string("no list")));
  return list(key, size, range);
}

std::vector<std::vector<double>> Reader::rows(const std::string &key, size_t columns, size_t max_rows,
                                              const Range &range) const {
  if (!has(key)) fail(key, "missing key");
  const YAML::Node &node = node_[key];
  if (!node.IsSequence() || node.size() == 0) fail(key, "expected a list of rows of " + std::to_string(columns) + " numbers");
  if (node.size() > max_rows)
    fail(key, "expected at most " + std::to_string(max_rows) + " rows, got " + std::to_string(node.size()));
  std::vector<std::vector<double>> result;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string row_key = key + "[" + std::to_string(i) + "]";
    YAML::Node holder;
    holder[row_key] = node[i];
    result.push_back(Reader(holder, path_, source_).vector(row_key, columns, range));
  }
  return result;
}

Vec3 Reader::unitVector(const std::string &key) const {
  const auto v = vector(key, 3, kCoordinateRange);
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n < 1e-9) fail(key, "must be a non-zero vector");
  return {v[0] / n, v[1] / n, v[2] / n};
}

Vec3 Reader::point(const std::string &key) const {
  const auto v = vector(key, 3, kCoordinateRange);
  return {v[0], v[1], v[2]};
}

}  // namespace primservo
