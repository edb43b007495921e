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
  csv_ << "iter,t,tracked,err_norm";
  for (const char *prefix : {"s_", "sd_"})
    for (size_t i = 0; i < feature_count; ++i) csv_ << "," << prefix << i;
  csv_ << ",v_x,v_y,v_z,w_x,w_y,w_z";
  if (simulate_) {
    for (size_t i = 0; i < feature_count; ++i) csv_ << ",gt_" << i;
    csv_ << ",cam_tx,cam_ty,cam_tz,cam_rx,cam_ry,cam_rz";
  }
  csv_ << "," << kSafetyColumns;
  csv_ << "\n" << std::setprecision(10);
  csv_.flush();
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
