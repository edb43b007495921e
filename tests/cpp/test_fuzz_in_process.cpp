// Fuzzing the command line in-process (issue 9): 300 seeded mutations of
// every shipped task through runCli() — the function main() calls — as
// `linkage --json`, and every 4th as `simulate --iterations 2`. The
// contract: exit 0, 2 or 3; exit 2 is one line on stderr and nothing on
// stdout; linkage's stdout is JSON; a simulate log holds finite velocities
// within control.max_velocity. A crash ends the test. (tests/python/test_fuzz.py
// does the same through the executable, fewer cases: each one is a process start.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "Cli.h"
#include "StopRequest.h"
#include "Subprocess.h"

namespace {

namespace fs = std::filesystem;

/// Mutations per shipped task: 300, or $PRIMSERVO_FUZZ_CASES_PER_TASK (scripts/fuzz.sh --in-process).
int casesPerTask() {
  const char *env = std::getenv("PRIMSERVO_FUZZ_CASES_PER_TASK");
  return env ? std::max(1, std::atoi(env)) : 300;
}
constexpr int kSimulateEvery = 4;

const char *const kSpecials[] = {".nan", ".inf", "-.inf", "0", "-1", "1e300", "-1e300", "1e-300", "5000000000",
                                 "abc", "~", "[]", "{}", "[1, 2]", "true", "auto", "180", "1e4", "-1e-9", "0.5"};

/// Seeded mutations of one task file's text.
class Mutator {
 public:
  explicit Mutator(unsigned seed) : rng_(seed) {}

  std::string mutate(const std::string &text, std::string &what) {
    YAML::Node root = YAML::Load(text);
    std::vector<YAML::Node> nodes;
    std::vector<std::pair<YAML::Node, std::string>> map_keys;  // (map, key) for deletions
    collect(root, nodes, map_keys);
    const int edits = 1 + static_cast<int>(pick(3) == 0) + static_cast<int>(pick(5) == 0);
    for (int e = 0; e < edits; ++e) {
      const double kind = uniform();
      if (kind < 0.15 && !map_keys.empty()) {
        auto &[map, key] = map_keys[pick(map_keys.size())];
        map.remove(key);
        what += "delete " + key + "; ";
        map_keys.clear();  // the tree changed: collect again next time
        nodes.clear();
        collect(root, nodes, map_keys);
        continue;
      }
      YAML::Node node = nodes[pick(nodes.size())];
      double value = 0;
      if (node.IsScalar() && kind < 0.5 && YAML::convert<double>::decode(node, value) && std::isfinite(value)) {
        const double scaled = kind < 0.3 ? value * (1 + 0.3 * normal_(rng_)) + 0.01 * normal_(rng_)
                                         : value * std::pow(10.0, static_cast<int>(pick(13)) - 6) * (pick(2) ? 1 : -1);
        std::ostringstream text_value;
        text_value.precision(17);
        text_value << scaled;
        node = text_value.str();
        what += "scale; ";
      } else {
        node = YAML::Load(kSpecials[pick(std::size(kSpecials))]);
        what += "special; ";
      }
    }
    YAML::Emitter out;
    out << root;
    std::string result = out.c_str();
    if (pick(10) < 3) result = textual(result, what);
    return result;
  }

 private:
  void collect(YAML::Node node, std::vector<YAML::Node> &nodes, std::vector<std::pair<YAML::Node, std::string>> &keys) {
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        keys.emplace_back(node, it->first.Scalar());
        nodes.push_back(it->second);
        collect(it->second, nodes, keys);
      }
    } else if (node.IsSequence()) {
      for (size_t i = 0; i < node.size(); ++i) {
        nodes.push_back(node[i]);
        collect(node[i], nodes, keys);
      }
    }
  }
  std::string textual(std::string text, std::string &what) {
    std::vector<std::string> lines;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    if (lines.empty()) lines.push_back("");
    const size_t i = pick(lines.size());
    switch (pick(7)) {
      case 0: lines.insert(lines.begin() + i, lines[i]); what += "duplicate line"; break;
      case 1: lines.push_back("---"); lines.push_back("name: second"); what += "second document"; break;
      case 2: lines[i].insert(pick(lines[i].size() + 1), 1, static_cast<char>(pick(2) ? 7 : 27)); what += "control char"; break;
      case 3: lines[i].insert(pick(lines[i].size() + 1), "\xff\xfe"); what += "bad utf-8"; break;
      case 4: what += "truncate"; return text.substr(0, pick(text.size()));
      case 5: lines[i] = lines[i].empty() ? "!tag x" : lines[i] + " !custom"; what += "tag"; break;
      default:
        if (!text.empty()) text[pick(text.size())] = static_cast<char>(pick(256));
        what += "flip byte";
        return text;
    }
    std::string result;
    for (const auto &line : lines) result += line + "\n";
    return result;
  }
  size_t pick(size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  double uniform() { return std::uniform_real_distribution<double>(0, 1)(rng_); }

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0, 1};
};

struct CliResult {
  int status;
  std::string out, err;
};

/// runCli() as main() calls it, with std::cout and std::cerr captured.
CliResult callCli(std::vector<std::string> args) {
  std::vector<char *> argv;
  for (auto &a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  auto *saved_out = std::cout.rdbuf(out.rdbuf());
  auto *saved_err = std::cerr.rdbuf(err.rdbuf());
  const int status = primservo::runCli(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(saved_out);
  std::cerr.rdbuf(saved_err);
  return {status, out.str(), err.str()};
}

/// The contract's verdict on one run ("" when it held).
std::string judge(const CliResult &r, bool simulate, const std::string &out_dir) {
  if (r.status != 0 && r.status != 2 && r.status != 3) return "exit " + std::to_string(r.status) + ": " + r.err;
  if (r.status == 2) {
    if (primservo::testing::lineCount(r.err) != 1 || r.err.back() != '\n') return "exit 2 without one line: " + r.err;
    if (!r.out.empty()) return "exit 2 wrote to stdout: " + r.out;
    return "";
  }
  if (!simulate) return nlohmann::json::accept(r.out) ? "" : "linkage printed no JSON: " + r.out;
  std::ifstream summary_file(out_dir + "/summary.json");
  const auto summary = nlohmann::json::parse(summary_file, nullptr, false);
  if (summary.is_discarded()) return "no summary";
  const double v_max = summary["control"]["max_velocity_m_s"], w_max = summary["control"]["max_velocity_rad_s"];
  std::ifstream log(out_dir + "/log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::string> header;
  std::stringstream head(line);
  for (std::string cell; std::getline(head, cell, ',');) header.push_back(cell);
  const auto first_v = std::find(header.begin(), header.end(), "v_x") - header.begin();
  while (std::getline(log, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (long c = 0; std::getline(cells, cell, ','); ++c) {
      if (c < first_v || c >= first_v + 6) continue;
      const double v = std::strtod(cell.c_str(), nullptr);
      if (!std::isfinite(v) || std::fabs(v) > (c < first_v + 3 ? v_max : w_max) * (1 + 1e-9))
        return "velocity " + cell + " sent in: " + line;
    }
  }
  return "";
}

}  // namespace

TEST(FuzzInProcess, MutatedShippedTasksKeepTheContract) {
  const fs::path work = fs::path(::testing::TempDir()) / ("primservo_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(work);
  std::map<std::string, int> exits;
  int task_index = 0;
  for (const auto &entry : fs::directory_iterator(std::string(PRIMSERVO_SOURCE_DIR) + "/data/tasks")) {
    std::ifstream file(entry.path());
    const std::string text((std::istreambuf_iterator<char>(file)), {});
    Mutator mutator(9000 + task_index++);
    const int cases = casesPerTask();
    for (int k = 0; k < cases; ++k) {
      std::string what;
      const std::string mutated = mutator.mutate(text, what);
      const std::string task = (work / "task.yaml").string();
      std::ofstream(task, std::ios::binary) << mutated;
      const CliResult linkage = callCli({"primservo", "linkage", task, "--json"});
      exits["linkage " + std::to_string(linkage.status)]++;
      EXPECT_EQ(judge(linkage, false, ""), "") << entry.path().filename() << " case " << k << " [" << what << "]\n" << mutated;
      if (k % kSimulateEvery) continue;
      const std::string out = (work / "out").string();
      const CliResult sim = callCli({"primservo", "simulate", task, "--out", out, "--iterations", "2", "-q", "--force"});
      exits["simulate " + std::to_string(sim.status)]++;
      EXPECT_EQ(judge(sim, true, out), "") << entry.path().filename() << " case " << k << " [" << what << "]\n" << mutated;
    }
  }
  primservo::StopRequest::clear();
  fs::remove_all(work);
  std::string counts;
  for (const auto &[k, n] : exits) counts += k + ": " + std::to_string(n) + "  ";
  std::cout << "fuzz: " << task_index << " tasks x " << casesPerTask() << " mutations; exits: " << counts << "\n";
  // The mutations reach both the checks and the loop.
  EXPECT_GT(exits["linkage 0"], 0) << counts;
  EXPECT_GT(exits["linkage 2"], 0) << counts;
  EXPECT_GT(exits["simulate 0"], 0) << counts;
}
