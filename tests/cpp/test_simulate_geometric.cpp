// simulate --geometric: features from the geometry (plus render.feature_noise)
// instead of rendered and tracked images, through the same control law and logs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "Subprocess.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

struct Log {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  size_t column(const std::string &name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error("no column " + name);
  }
};

Log readLog(const std::string &dir) {
  std::ifstream file(dir + "/log.csv");
  Log log;
  std::string line, cell;
  std::getline(file, line);
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) log.header.push_back(cell);
  while (std::getline(file, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    while (std::getline(row, cell, ',')) values.push_back(std::stod(cell));
    log.rows.push_back(values);
  }
  return log;
}

/// A shipped task with its render line replaced, in a file of its own: ctest
/// runs the tests of this file in parallel processes, which must not share it.
std::string taskWithRender(const std::string &shipped, const std::string &render) {
  const std::string text = readFile(shippedTask(shipped));
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string name = shipped + "_geometric_" + test + "_" + std::to_string(std::hash<std::string>{}(render));
  return writeTask(name, std::regex_replace(text, std::regex("render: .*"), "render: " + render));
}

std::string simulateGeometric(const std::string &task_path, const std::string &name) {
  SimulateOptions options;
  options.task_path = task_path;
  options.out_dir = ::testing::TempDir() + "geometric_" + name;
  options.quiet = true;
  options.geometric = true;
  std::filesystem::remove_all(options.out_dir);
  EXPECT_EQ(runSimulate(options), 0);
  return options.out_dir;
}

double standardDeviation(const std::vector<double> &v, double &mean) {
  double sum = 0, sum2 = 0;
  for (double x : v) sum += x, sum2 += x * x;
  mean = sum / v.size();
  return std::sqrt(sum2 / v.size() - mean * mean);
}

}  // namespace

TEST(SimulateGeometric, CylinderConvergesWithTheGeometrysFeatures) {
  const std::string out = simulateGeometric(shippedTask("cylinder"), "cylinder");
  const Log log = readLog(out);
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  ASSERT_EQ(log.rows.size(), 630u);
  EXPECT_TRUE(summary["geometric"].get<bool>());
  EXPECT_EQ(summary["timing_us"]["render"]["count"], 0);
  EXPECT_LT(summary["convergence_iteration"].get<int>(), 200);
  EXPECT_LT(log.rows[199][log.column("err_norm")], 1e-3);
  // Without noise the features are the geometry's, in every row.
  for (const auto &row : log.rows)
    for (size_t i = 0; i < 4; ++i)
      ASSERT_NEAR(row[log.column("s_" + std::to_string(i))], row[log.column("gt_" + std::to_string(i))], 1e-12);
}

TEST(SimulateGeometric, NoisyFeaturesHaveTheSetSigma) {
  struct Case {
    std::string task;
    double sigma;
    size_t features;
  };
  for (const Case &c : {Case{"cylinder", 1e-3, 4}, Case{"sphere", 1e-5, 3}}) {
    SCOPED_TRACE(c.task);
    std::ostringstream render;
    render << "{feature_noise: " << c.sigma << ", seed: 3}";
    const std::string out = simulateGeometric(taskWithRender(c.task, render.str()), c.task + "_noisy");
    const Log log = readLog(out);
    // Feature by feature: σ within 6 % (a few hundred samples each), mean within 4 standard errors.
    for (size_t i = 0; i < c.features; ++i) {
      const size_t s = log.column("s_" + std::to_string(i)), gt = log.column("gt_" + std::to_string(i));
      std::vector<double> r;
      for (const auto &row : log.rows) r.push_back(std::remainder(row[s] - row[gt], 2 * M_PI));
      double mean;
      const double sigma = standardDeviation(r, mean);
      EXPECT_NEAR(sigma, c.sigma, 0.06 * c.sigma) << "feature " << i;
      EXPECT_NEAR(mean, 0.0, 4 * c.sigma / std::sqrt(double(r.size()))) << "feature " << i;
    }
  }
}

TEST(SimulateGeometric, SameSeedSameRunOtherSeedOtherNoise) {
  const std::string a = simulateGeometric(taskWithRender("sphere", "{feature_noise: 1e-5, seed: 4}"), "seed_a");
  const std::string b = simulateGeometric(taskWithRender("sphere", "{feature_noise: 1e-5, seed: 4}"), "seed_b");
  const std::string c = simulateGeometric(taskWithRender("sphere", "{feature_noise: 1e-5, seed: 5}"), "seed_c");
  EXPECT_EQ(readFile(a + "/log.csv"), readFile(b + "/log.csv"));
  EXPECT_NE(readFile(a + "/log.csv"), readFile(c + "/log.csv"));
}

TEST(SimulateGeometric, NegativeFeatureNoiseIsBadInputNamingTheKey) {
  const std::string path = taskWithRender("sphere", "{feature_noise: -1}");
  const auto r = runPrimservo("simulate " + path + " --geometric --out " + ::testing::TempDir() + "geometric_bad -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("render.feature_noise"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
}
