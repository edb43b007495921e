#pragma once
// Shared by the `primservo run` tests: temporary folders, task files,
// sequences rendered along known camera trajectories (clean frames, with the
// ground-truth features of each), log.csv reading and subprocess calls.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visp3/core/vpMath.h>
#include <visp3/io/vpImageIo.h>

#include "Commands.h"
#include "Renderer.h"
#include "ServoSession.h"
#include "Task.h"
#include "Tracking.h"

namespace primservo::testing {

namespace fs = std::filesystem;

/// A fresh folder under the system's temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "primservo_run_XXXXXX").string();
    path_ = mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ignored;
    if (!std::getenv("PRIMSERVO_KEEP_TEST_DIRS")) fs::remove_all(path_, ignored);
  }
  std::string operator/(const std::string &name) const { return (fs::path(path_) / name).string(); }
  const std::string &path() const { return path_; }

 private:
  std::string path_;
};

inline std::string writeFile(const std::string &path, const std::string &text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

/// cMo from a translation (m) and a θu rotation (degrees).
inline vpHomogeneousMatrix pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  return vpHomogeneousMatrix(tx, ty, tz, vpMath::rad(rx), vpMath::rad(ry), vpMath::rad(rz));
}

const char *const kCamera = "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}\n";

/// The paper's cylinder task (Fig. 2) with an optional init block for the cylinder.
inline std::string cylinderTask(const std::string &init = "") {
  return std::string("name: run-cylinder\n") + kCamera +
         "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 2.0" +
         (init.empty() ? "" : ", init: " + init) +
         "}\n"
         "pose: {desired: [0, 0, 1, 0, 0, 0]}\n"
         "control: {lambda: 1.0, dt: 0.04, iterations: 100}\n"
         "tracker: {range: 10, threshold: 15000, sample_step: 3, mask_size: 5}\n"
         "render: {noise_sigma: 0, seed: 1}\n";
}

/// The paper's sphere task (Fig. 3).
inline std::string sphereTask(const std::string &init = "") {
  return std::string("name: run-sphere\n") + kCamera +
         "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.018" + (init.empty() ? "" : ", init: " + init) +
         "}\n"
         "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\n"
         "control: {lambda: 0.5, dt: 0.04, iterations: 100}\n"
         "tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5, ellipse_sample_step: 3}\n"
         "render: {noise_sigma: 0, seed: 1}\n";
}

/// Slow orbit and approach of the cylinder: the limbs drift, turn and widen.
inline std::vector<vpHomogeneousMatrix> cylinderTrajectory(int frames) {
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < frames; ++k)
    poses.push_back(pose(0.05 - 0.001 * k, 0.02, 1.1 - 0.004 * k, 4, 6 + 0.25 * k, 8 - 0.1 * k));
  return poses;
}

/// Slow approach of the sphere with a lateral drift.
inline std::vector<vpHomogeneousMatrix> sphereTrajectory(int frames) {
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < frames; ++k) poses.push_back(pose(0.03 - 0.0006 * k, -0.02 + 0.0004 * k, 0.62 - 0.003 * k, 5, -8, 10));
  return poses;
}

using FrameEdit = std::function<void(int, vpImage<unsigned char> &)>;

/// Renders the task's scene along `poses` into dir/frame.%04d.png (frames
/// numbered from `first`) and returns the ground-truth features of each frame.
inline std::vector<std::vector<double>> renderSequence(const std::string &task_path, const std::vector<vpHomogeneousMatrix> &poses,
                                                       const std::string &dir, const RenderSettings &settings = {},
                                                       const FrameEdit &edit = {}, int first = 0) {
  const Task task = loadTask(task_path);
  ServoSession session(task);
  Renderer renderer(task.scene, task.camera.cam, task.camera.width, task.camera.height, settings);
  fs::create_directories(dir);
  std::vector<std::vector<double>> truth;
  vpImage<unsigned char> I;
  for (size_t k = 0; k < poses.size(); ++k) {
    renderer.render(poses[k], I);
    if (edit) edit(static_cast<int>(k), I);
    char name[64];
    std::snprintf(name, sizeof name, "frame.%04d.png", static_cast<int>(k) + first);
    vpImageIo::write(I, (fs::path(dir) / name).string());
    truth.push_back(session.groundTruth(poses[k]));
  }
  return truth;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  size_t column(const std::string &name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(size_t row, const std::string &name) const { return rows.at(row).at(column(name)); }
};

inline Csv readCsv(const std::string &path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return csv;
  std::stringstream head(line);
  for (std::string cell; std::getline(head, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::vector<double> row;
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    csv.rows.push_back(row);
  }
  return csv;
}

inline nlohmann::json readJson(const std::string &path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

struct Process {
  int status = -1;
  std::string err;
};

/// Runs the primservo executable with `args` (shell-quoted by the caller).
inline Process runPrimservo(const std::string &args, const std::string &err_file) {
  const std::string command = std::string(PRIMSERVO_EXECUTABLE) + " " + args + " > /dev/null 2> " + err_file;
  const int raw = std::system(command.c_str());
  Process p;
  p.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  p.err = text.str();
  return p;
}

inline int lineCount(const std::string &text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// Largest |s − gt| of every feature over the rows of a run's log, in the
/// units of the issue: pixels for ρ and centres, degrees for θ.
struct FeatureErrors {
  std::map<std::string, double> worst;
  std::string str() const {
    std::ostringstream text;
    for (const auto &[name, value] : worst) text << name << "=" << value << " ";
    return text.str();
  }
};

inline FeatureErrors compareToTruth(const Csv &log, const std::vector<std::string> &names,
                                    const std::vector<std::vector<double>> &truth, double px) {
  FeatureErrors errors;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    const int k = static_cast<int>(log.at(r, "iter"));
    if (log.at(r, "tracked") != 1) continue;
    for (size_t i = 0; i < names.size(); ++i) {
      double e = log.at(r, "s_" + std::to_string(i)) - truth.at(k).at(i);
      const std::string &full = names[i];
      const std::string name = full.substr(full.find(':') == std::string::npos ? 0 : full.find(':') + 1);
      if (name.rfind("theta", 0) == 0) e = vpMath::deg(std::remainder(e, 2 * M_PI));
      else if (name.rfind("rho", 0) == 0 || name == "xc" || name == "yc" || name == "x" || name == "y") e *= px;
      errors.worst[full] = std::max(errors.worst[full], std::fabs(e));
    }
  }
  return errors;
}

}  // namespace primservo::testing
