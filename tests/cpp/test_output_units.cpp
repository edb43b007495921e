// One set of units (issue 13, point 4): files for machines in SI (θ in
// radians) with the unit named beside every value, what a person reads in
// the task file's units (θ in degrees), and s_d pasted from a summary into a
// task file gives the same s_d.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "LinkageCommand.h"
#include "Subprocess.h"
#include "Task.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

std::vector<std::string> logHeader(const std::string &dir) {
  std::ifstream file(dir + "/log.csv");
  std::string line, cell;
  std::getline(file, line);
  std::stringstream header(line);
  std::vector<std::string> columns;
  while (std::getline(header, cell, ',')) columns.push_back(cell);
  return columns;
}

/// `simulate --geometric` of a shipped task (no images: fast), in a folder of this test's own.
std::string simulateGeometric(const std::string &shipped, int iterations) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  SimulateOptions options;
  options.task_path = shippedTask(shipped);
  options.out_dir = ::testing::TempDir() + "units_" + shipped + "_" + test + "_" + std::to_string(::getpid());
  options.geometric = true;
  options.iterations = iterations;
  options.quiet = true;
  options.force = true;
  EXPECT_EQ(runSimulate(options), 0);
  return options.out_dir;
}

nlohmann::json summaryOf(const std::string &dir) { return nlohmann::json::parse(readFile(dir + "/summary.json")); }

/// The shipped task with pose.desired removed and s_d given as `desired_features` (and its depth).
std::string pastedTask(const std::string &shipped, const nlohmann::json &for_task_file, double depth) {
  std::string text = readFile(shippedTask(shipped));
  text = std::regex_replace(text, std::regex("  desired: .*\n"), "");
  text += "desired_features: " + for_task_file["desired_features"].dump() + "\n";
  text += "desired_depth: " + std::to_string(depth) + "\n";
  return writeTask(shipped + "_pasted_" + std::to_string(::getpid()), text);
}

}  // namespace

TEST(OutputUnits, SummaryNamesTheUnitOfEveryFeatureAndLogColumn) {
  const std::string dir = simulateGeometric("cylinder", 5);
  const auto s = summaryOf(dir);
  ASSERT_EQ(s["feature_units"].size(), s["feature_names"].size());
  for (size_t i = 0; i < s["feature_names"].size(); ++i) {
    const std::string name = s["feature_names"][i], unit = s["feature_units"][i];
    EXPECT_EQ(unit, name.rfind("theta", 0) == 0 ? "rad" : "normalised") << name;
  }
  for (const auto &column : logHeader(dir)) EXPECT_TRUE(s["log_units"].contains(column)) << column;
  EXPECT_EQ(s["log_units"].size(), logHeader(dir).size());
  EXPECT_EQ(s["log_units"]["w_x"], "rad/s");
  EXPECT_EQ(s["log_units"]["cam_rz"], "rad (theta u)");
  EXPECT_EQ(s["log_units"]["s_1"], "rad");  // theta1
  // The velocity limit in SI, named so (the task file says [m/s, deg/s]).
  EXPECT_DOUBLE_EQ(s["control"]["max_velocity_m_s"].get<double>(), 1.0);
  EXPECT_NEAR(s["control"]["max_velocity_rad_s"].get<double>(), M_PI / 2, 1e-12);
  EXPECT_FALSE(s["control"].contains("max_velocity"));
  ASSERT_FALSE(s["secondary"].empty());
  for (const auto &segment : s["secondary"]) EXPECT_EQ(segment["unit"], "m/s");  // both on vx
  // θ2 = π in SI; 180 as a task file takes it.
  EXPECT_NEAR(s["desired_features_rad"][3].get<double>(), M_PI, 1e-9);
  EXPECT_NEAR(s["for_task_file"]["desired_features"][3].get<double>(), 180.0, 1e-7);
  // The old key held radians under a task file's name: gone, so a paste of it fails loudly.
  EXPECT_FALSE(s.contains("desired_features"));
}

TEST(OutputUnits, SummaryDesiredFeaturesPastedIntoATaskFileGiveTheSameSd) {
  // Cylinder: the depth of L at s_d is the distance to the axis (1 m); line: the distance of its plane.
  for (const auto &[shipped, depth] : {std::pair{"cylinder", 1.0}, std::pair{"line", 1.0}}) {
    const auto s = summaryOf(simulateGeometric(shipped, 2));
    const Task pasted = loadTask(pastedTask(shipped, s["for_task_file"], depth));
    const TaskLinkage linkage = computeTaskLinkage(pasted);
    ASSERT_EQ(linkage.desired_features.size(), s["desired_features_rad"].size()) << shipped;
    for (size_t i = 0; i < linkage.desired_features.size(); ++i)
      EXPECT_NEAR(linkage.desired_features[i], s["desired_features_rad"][i].get<double>(), 1e-9) << shipped << " " << i;
  }
}

TEST(OutputUnits, LinkageJsonIsSiWithUnitsAndATaskFileForm) {
  const auto r = runPrimservo("linkage " + shippedTask("cylinder") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["feature_units"], nlohmann::json({"normalised", "rad", "normalised", "rad"}));
  EXPECT_NEAR(j["desired_features_rad"][3].get<double>(), M_PI, 1e-9);
  EXPECT_NEAR(j["for_task_file"]["desired_features"][3].get<double>(), 180.0, 1e-7);
  EXPECT_EQ(j["linkage"], "cylindrical");
  EXPECT_EQ(j["linkage_paper"], "prismatic/revolute");
}

TEST(OutputUnits, LinkageTextShowsAnglesInDegreesAndNoMinusZero) {
  const auto cylinder = runPrimservo("linkage " + shippedTask("cylinder"));
  ASSERT_EQ(cylinder.status, 0) << cylinder.err;
  EXPECT_NE(cylinder.out.find("theta1=0° rho2=-0.040032 theta2=180°"), std::string::npos) << cylinder.out;
  EXPECT_EQ(cylinder.out.find("3.14159"), std::string::npos) << cylinder.out;
  EXPECT_NE(cylinder.out.find("θ in degrees"), std::string::npos);
  // real_line's s_d is (0, 0): printed as 0, not -0.
  const auto line = runPrimservo("linkage " + shippedTask("real_line"));
  ASSERT_EQ(line.status, 0) << line.err;
  EXPECT_NE(line.out.find("rho=0 theta=0°"), std::string::npos) << line.out;
  EXPECT_EQ(line.out.find("=-0 "), std::string::npos) << line.out;
  EXPECT_EQ(line.out.find("=-0°"), std::string::npos) << line.out;
}

TEST(OutputUnits, RunSummarySaysTheIterationsItRan) {
  // real_line.yaml leaves control.iterations at its default (300); the sequence has 33 frames.
  const std::string images = "/usr/share/visp-images-data/ViSP-images/line/image.%04d.pgm";
  if (!std::filesystem::exists("/usr/share/visp-images-data/ViSP-images/line/image.0001.pgm"))
    GTEST_SKIP() << "visp-images-data is not installed";
  const std::string out = ::testing::TempDir() + "units_run_" + std::to_string(::getpid());
  const auto r = runPrimservo("run " + shippedTask("real_line") + " --images '" + images + "' --out " + out + " --force -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["control"]["iterations"], s["iterations"]);
  EXPECT_NE(s["control"]["iterations"].get<int>(), 300);
  EXPECT_EQ(s["log_units"].size(), logHeader(out).size());
}
