#pragma once
// The output folder of a run: log.csv written row by row (flushed, so a
// killed run keeps its rows), summary.json at the end, the task file copied
// beside them so that every folder says how it was made. The last columns
// of a row are loop safety's: `saturated`, then the commanded T_c
// (vcmd_x, vcmd_y, vcmd_z, wcmd_x, wcmd_y, wcmd_z) beside v_x..w_z sent.

#include <array>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace primservo {

struct LogRow {
  int iteration = 0;
  double t = 0;
  bool tracked = true;
  double err_norm = 0;
  std::vector<double> s, s_d;
  std::array<double, 6> v{};                 ///< velocity sent (applied), camera frame, m/s and rad/s
  std::array<double, 6> v_cmd{};             ///< T_c as the control law gave it, before CommandSafety
  bool saturated = false;                    ///< v is v_cmd scaled down to control.max_velocity
  std::vector<double> ground_truth;          ///< simulate only
  std::optional<std::array<double, 6>> oMc;  ///< camera pose in the object frame (t, θu rad), simulate only
};

class RunLog {
 public:
  /// Column names that loop safety appends at the end of every row.
  static const char *const kSafetyColumns;
  /// Creates `out_dir` and log.csv with its header. Throws std::invalid_argument
  /// naming the folder when it cannot be written.
  RunLog(const std::string &out_dir, size_t feature_count, bool simulate);
  void write(const LogRow &row);

 private:
  size_t feature_count_;
  bool simulate_;
  std::ofstream csv_;
};

/// log.csv's columns in order, each with its unit (`feature_units`: the unit
/// of each feature of s, e.g. "rad" for θ): the header, and summary.json's `log_units`.
std::vector<std::pair<std::string, std::string>> logColumnUnits(const std::vector<std::string> &feature_units,
                                                                bool simulate);

/// Median and 99th percentile of per-iteration durations of one stage.
class StageTimes {
 public:
  void add(double microseconds) { samples_.push_back(microseconds); }
  nlohmann::json summary() const;
  double median() const;

 private:
  double percentile(double q) const;
  std::vector<double> samples_;
};

/// Writes summary.json (atomically: a partial file is never left behind).
void writeSummary(const std::string &out_dir, const nlohmann::json &summary);

/// Copies the task file into the output folder as task.yaml.
void copyTaskFile(const std::string &task_path, const std::string &out_dir);

}  // namespace primservo
