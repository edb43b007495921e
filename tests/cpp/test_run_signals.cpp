// Interrupted runs (issue 9, point 5), through the executable: SIGINT and
// SIGTERM end simulate after the current row, whose command is zero, with
// summary.json saying `interrupted: true` and exit 130 / 143; SIGKILL leaves
// a log whose every complete row is well-formed.
#include "test_run_support.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace primservo {
namespace {

using namespace primservo::testing;

/// A long simulate run started in the background; the test signals it once
/// its log has a few rows.
struct BackgroundRun {
  TempDir dir;
  pid_t pid = -1;
  std::string out = dir / "out";

  BackgroundRun() {
    const std::string task = writeFile(dir / "task.yaml", std::string("name: long\n") + kCamera +
                                                              "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n"
                                                              "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0.01, 0, 0.55, 0, 0, 0]}\n"
                                                              "control: {lambda: 0.5, iterations: 1000000}\n");
    pid = fork();
    if (pid == 0) {
      const std::string err = dir / "stderr.txt";
      freopen("/dev/null", "w", stdout);
      freopen(err.c_str(), "w", stderr);
      execl(PRIMSERVO_EXECUTABLE, PRIMSERVO_EXECUTABLE, "simulate", task.c_str(), "--out", out.c_str(), "-q",
            static_cast<char *>(nullptr));
      _exit(127);
    }
  }
  ~BackgroundRun() {
    if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
  /// Waits (at most a minute: a broken build, not a slow machine) for `rows` rows.
  bool waitForRows(size_t rows) const {
    for (int i = 0; i < 600; ++i) {
      if (readCsv(out + "/log.csv").rows.size() >= rows) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  /// Sends `signal` and returns how the process ended: its exit status, or -signal.
  int signalAndWait(int signal) {
    kill(pid, signal);
    int raw = 0;
    waitpid(pid, &raw, 0);
    pid = -1;
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw);
  }
};

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, EndsAfterTheCurrentRowWithZeroVelocityAndSaysSo) {
  BackgroundRun run;
  ASSERT_GT(run.pid, 0);
  ASSERT_TRUE(run.waitForRows(5)) << "the run did not start";
  EXPECT_EQ(run.signalAndWait(GetParam()), 128 + GetParam());
  const Csv log = readCsv(run.out + "/log.csv");
  ASSERT_FALSE(log.rows.empty());
  const size_t last = log.rows.size() - 1;
  for (const char *v : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) EXPECT_EQ(log.at(last, v), 0.0) << v;
  // The row before was a real command: the zero is the interruption's.
  EXPECT_NE(log.at(last - 1, "v_z"), 0.0);
  const auto summary = readJson(run.out + "/summary.json");
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_FALSE(summary["converged"].get<bool>());
  EXPECT_EQ(summary["reason"], std::string("interrupted by ") + (GetParam() == SIGINT ? "SIGINT" : "SIGTERM"));
  EXPECT_EQ(summary["iterations"].get<size_t>(), log.rows.size());
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, Interrupt, ::testing::Values(SIGINT, SIGTERM));

TEST(Interrupt, SigkillLeavesAWellFormedLog) {
  BackgroundRun run;
  ASSERT_GT(run.pid, 0);
  ASSERT_TRUE(run.waitForRows(5)) << "the run did not start";
  EXPECT_EQ(run.signalAndWait(SIGKILL), -SIGKILL);
  std::ifstream in(run.out + "/log.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::stringstream lines(text.substr(0, text.rfind('\n') + 1));  // complete lines only
  std::string line;
  std::getline(lines, line);
  const size_t columns = std::count(line.begin(), line.end(), ',') + 1;
  size_t rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, static_cast<long>(columns)) << line;
    ++rows;
  }
  EXPECT_GE(rows, 5u);
  EXPECT_FALSE(fs::exists(run.out + "/summary.json.partial"));
}

}  // namespace
}  // namespace primservo
