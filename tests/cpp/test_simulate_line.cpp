// A line in simulate (issue 13, point 7): the renderer draws it as the straight
// edge of a half-plane, the tracker follows that edge, and the closed loop on
// (ρ, θ) converges with the four free motions of a line's virtual linkage.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <visp3/core/vpMath.h>

#include "Commands.h"
#include "Renderer.h"
#include "Subprocess.h"
#include "Task.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

constexpr double kPx = 800, kBackground = 60;

/// The line of data/tasks/line.yaml: through (0.05, 0, 0), 10° off the object's y axis.
LinePrimitive testLine(std::optional<Vec3> half_plane) {
  LinePrimitive line;
  line.point = {0.05, 0, 0};
  line.direction = {std::sin(vpMath::rad(10)), std::cos(vpMath::rad(10)), 0};
  line.half_plane = half_plane;
  return line;
}

/// Where the edge crosses row i, from the covered areas of the row's pixels
/// (the half-plane's grey is linear in the covered area), and on which side it lies.
double edgeCrossing(const vpImage<unsigned char> &I, int i, int j0, int j1, bool board_on_the_right) {
  double covered = 0;
  for (int j = j0; j <= j1; ++j) covered += (I[i][j] - kBackground) / (Renderer::kSquareGrey - kBackground);
  return board_on_the_right ? (j1 + 0.5) - covered : (j0 - 0.5) + covered;
}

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

/// The shipped line task simulated once per test process.
const std::string &simulatedLine() {
  static const std::string dir = [] {
    const std::string out = ::testing::TempDir() + "simulate_line_" + std::to_string(::getpid());
    std::filesystem::remove_all(out);
    SimulateOptions options;
    options.task_path = shippedTask("line");
    options.out_dir = out;
    options.quiet = true;
    EXPECT_EQ(runSimulate(options), 0);
    return out;
  }();
  return dir;
}

}  // namespace

TEST(RenderLine, EdgeOfTheHalfPlaneIsWhereTheLineProjects) {
  // Seen from 1 m, the line crosses the image row v = 240 (y = 0) at x = 0.05: u = 360.
  const vpHomogeneousMatrix cMo(0, 0, 1, 0, 0, 0);
  const Vec3 camera{0, 0, -1};
  for (const bool right : {true, false}) {
    LinePrimitive line = testLine(std::nullopt);
    line.half_plane = right ? defaultHalfPlane(line, camera) : Vec3{-std::cos(vpMath::rad(10)), std::sin(vpMath::rad(10)), 0};
    Renderer renderer({line}, vpCameraParameters(kPx, kPx, 320, 240), 640, 480, RenderSettings{});
    vpImage<unsigned char> I;
    renderer.render(cMo, I);
    // The default faces the camera and lies on +x here (s = v̂ × d).
    EXPECT_EQ(I[240][330], right ? 60 : 200);
    EXPECT_EQ(I[240][390], right ? 200 : 60);
    EXPECT_NEAR(edgeCrossing(I, 240, 340, 380, right), 360.0, 0.02) << (right ? "right" : "left");
    // Row 40 (y = -0.25): the line is at x = 0.05 + 0.25 tan 10°.
    EXPECT_NEAR(edgeCrossing(I, 40, 300, 350, right), 320 + kPx * (0.05 - 0.25 * std::tan(vpMath::rad(10))), 0.02);
  }
}

TEST(RenderLine, DefaultHalfPlaneFacesTheDesiredCamera) {
  const Task task = loadTask(shippedTask("line"));
  const auto &line = std::get<LinePrimitive>(task.scene.at(0));
  ASSERT_TRUE(line.half_plane.has_value());
  const Vec3 s = *line.half_plane, d = line.direction;
  EXPECT_NEAR(s[0] * d[0] + s[1] * d[1] + s[2] * d[2], 0.0, 1e-12);  // orthogonal to the line
  // The plane's normal d × s points to the desired camera, at (0, 0, -1) in the object frame.
  const Vec3 n{d[1] * s[2] - d[2] * s[1], d[2] * s[0] - d[0] * s[2], d[0] * s[1] - d[1] * s[0]};
  const Vec3 to_camera{-0.05, 0, -1};
  EXPECT_GT(n[0] * to_camera[0] + n[1] * to_camera[1] + n[2] * to_camera[2], 0.99);
}

TEST(RenderLine, HalfPlaneKeyIsCheckedAndKept) {
  const std::string base = readFile(shippedTask("line"));
  auto withHalfPlane = [&](const std::string &value) {
    std::string text = base;
    const std::string old = "direction: [0.1736482, 0.9848078, 0]}";
    text.replace(text.find(old), old.size(), "direction: [0.1736482, 0.9848078, 0], half_plane: " + value + "}");
    return writeTask("line_half_plane_" + std::to_string(std::hash<std::string>{}(value)), text);
  };
  const auto &given = std::get<LinePrimitive>(loadTask(withHalfPlane("[-1, 0, 0]")).scene.at(0));
  ASSERT_TRUE(given.half_plane.has_value());
  EXPECT_LT((*given.half_plane)[0], -0.98);  // the part orthogonal to the line, normalised
  try {
    loadTask(withHalfPlane("[0.1736482, 0.9848078, 0]"));
    FAIL() << "a half-plane along the line was accepted";
  } catch (const ConfigError &error) {
    EXPECT_NE(std::string(error.what()).find("scene[0].half_plane"), std::string::npos) << error.what();
  }
}

TEST(SimulateLine, ConvergesToTheDesiredFeatures) {
  const auto summary = nlohmann::json::parse(readFile(simulatedLine() + "/summary.json"));
  EXPECT_FALSE(summary["tracking_lost"].get<bool>());
  EXPECT_TRUE(summary["converged"].get<bool>()) << summary.dump(1);
  EXPECT_LT(summary["final_err_norm"].get<double>(), 1e-3);
  const Log log = readLog(simulatedLine());
  ASSERT_EQ(log.rows.size(), 200u);
  EXPECT_GT(log.rows.front()[log.column("err_norm")], 0.02);  // it started away from s_d
  for (size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(log.rows.back()[log.column("s_" + std::to_string(i))], log.rows.back()[log.column("sd_" + std::to_string(i))],
                1e-3);
}

TEST(SimulateLine, TrackedLineFollowsTheGroundTruth) {
  const Log log = readLog(simulatedLine());
  const size_t rho = log.column("s_0"), theta = log.column("s_1"), tracked = log.column("tracked");
  double worst_rho_px = 0, worst_theta_deg = 0;
  for (const auto &row : log.rows) {
    ASSERT_EQ(row[tracked], 1.0);
    worst_rho_px = std::max(worst_rho_px, kPx * std::fabs(row[rho] - row[log.column("gt_0")]));
    worst_theta_deg = std::max(worst_theta_deg, vpMath::deg(std::fabs(row[theta] - row[log.column("gt_1")])));
  }
  EXPECT_LT(worst_rho_px, 0.5);
  EXPECT_LT(worst_theta_deg, 0.2);
}

TEST(SimulateLine, LinkageLeavesFourFreeMotions) {
  const auto summary = nlohmann::json::parse(readFile(simulatedLine() + "/summary.json"));
  EXPECT_EQ(summary["rank"].get<int>(), 2);
  const auto r = runPrimservo("linkage " + shippedTask("line") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kernel"].size(), 4u);
  EXPECT_EQ(j["free_motions"].size(), 4u);
  EXPECT_EQ(j["linkage"], summary["linkage"]);
}
