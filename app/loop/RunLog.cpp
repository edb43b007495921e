#include "RunLog.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

namespace primservo {

const char *const RunLog::kSafetyColumns = "saturated,vcmd_x,vcmd_y,vcmd_z,wcmd_x,wcmd_y,wcmd_z";

RunLog::RunLog(const std::string &out_dir, size_t feature_count, bool simulate)
    : feature_count_(feature_count), simulate_(simulate) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::invalid_argument("--out " + out_dir + ": cannot create the folder (" + error.message() + ")");
  const std::string path = (std::filesystem::path(out_dir) / "log.csv").string();
  csv_.open(path);
  if (!csv_) throw std::invalid_argument("--out " + out_dir + ": cannot write " + path);
  const auto columns = logColumnUnits(std::vector<std::string>(feature_count, ""), simulate);
  for (size_t k = 0; k < columns.size(); ++k) csv_ << (k ? "," : "") << columns[k].first;
  csv_ << "\n" << std::setprecision(10);
  csv_.flush();
}

std::vector<std::pair<std::string, std::string>> logColumnUnits(const std::vector<std::string> &feature_units,
                                                                bool simulate) {
  std::vector<std::pair<std::string, std::string>> columns = {
      {"iter", "iteration"}, {"t", "s"}, {"tracked", "0/1"}, {"err_norm", "norm of s - s_d in the units of s"}};
  for (const char *prefix : {"s_", "sd_"})
    for (size_t i = 0; i < feature_units.size(); ++i) columns.push_back({prefix + std::to_string(i), feature_units[i]});
  const char *velocity[6][2] = {{"x", "m/s"}, {"y", "m/s"}, {"z", "m/s"}, {"x", "rad/s"}, {"y", "rad/s"}, {"z", "rad/s"}};
  for (int i = 0; i < 6; ++i) columns.push_back({std::string(i < 3 ? "v_" : "w_") + velocity[i][0], velocity[i][1]});
  if (simulate) {
    for (size_t i = 0; i < feature_units.size(); ++i) columns.push_back({"gt_" + std::to_string(i), feature_units[i]});
    for (const char *axis : {"tx", "ty", "tz"}) columns.push_back({std::string("cam_") + axis, "m"});
    for (const char *axis : {"rx", "ry", "rz"}) columns.push_back({std::string("cam_") + axis, "rad (theta u)"});
  }
  columns.push_back({"saturated", "0/1"});
  for (int i = 0; i < 6; ++i)
    columns.push_back({std::string(i < 3 ? "vcmd_" : "wcmd_") + velocity[i][0], velocity[i][1]});
  return columns;
}

void RunLog::write(const LogRow &row) {
  auto values = [&](const std::vector<double> &v) {
    for (size_t i = 0; i < feature_count_; ++i) csv_ << "," << (i < v.size() ? v[i] : NAN);
  };
  csv_ << row.iteration << "," << row.t << "," << (row.tracked ? 1 : 0) << "," << row.err_norm;
  values(row.s);
  values(row.s_d);
  for (double v : row.v) csv_ << "," << v;
  if (simulate_) {
    values(row.ground_truth);
    for (int i = 0; i < 6; ++i) csv_ << "," << (row.oMc ? (*row.oMc)[i] : NAN);
  }
  csv_ << "," << (row.saturated ? 1 : 0);
  for (double v : row.v_cmd) csv_ << "," << v;
  csv_ << "\n";
  csv_.flush();
}

double StageTimes::percentile(double q) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double position = q * (sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - below) * (sorted[above] - sorted[below]);
}

double StageTimes::median() const { return percentile(0.5); }

nlohmann::json StageTimes::summary() const {
  return {{"median", percentile(0.5)}, {"p99", percentile(0.99)}, {"count", samples_.size()}};
}

void writeSummary(const std::string &out_dir, const nlohmann::json &summary) {
  const auto path = std::filesystem::path(out_dir) / "summary.json";
  const auto partial = std::filesystem::path(out_dir) / "summary.json.partial";
  {
    std::ofstream file(partial);
    if (!file) throw std::runtime_error("cannot write " + partial.string());
    file << summary.dump(2) << "\n";
  }
  std::filesystem::rename(partial, path);
}

void copyTaskFile(const std::string &task_path, const std::string &out_dir) {
  const auto target = std::filesystem::path(out_dir) / "task.yaml";
  std::error_code error;
  if (std::filesystem::equivalent(task_path, target, error)) return;
  std::filesystem::copy_file(task_path, target, std::filesystem::copy_options::overwrite_existing, error);
}

}  // namespace primservo
