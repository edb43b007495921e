#pragma once
// Runs the primservo executable as a user would and captures what it printed.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace primservo::testing {

struct ProcessResult {
  int status = -1;
  std::string out, err;
};

inline std::string readFile(const std::string &path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// Runs `PRIMSERVO_EXECUTABLE arguments` through the shell.
inline ProcessResult runPrimservo(const std::string &arguments) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "primservo_run_" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++);
  const std::string command = std::string(PRIMSERVO_EXECUTABLE) + " " + arguments + " > " + base + ".out 2> " +
                              base + ".err < /dev/null";
  const int raw = std::system(command.c_str());
  ProcessResult result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = readFile(base + ".out");
  result.err = readFile(base + ".err");
  return result;
}

inline std::string shippedTask(const std::string &name) {
  return std::string(PRIMSERVO_SOURCE_DIR) + "/data/tasks/" + name + ".yaml";
}

/// Writes a task file into the test's temp folder and returns its path.
inline std::string writeTask(const std::string &name, const std::string &yaml) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << yaml;
  return path;
}

inline size_t lineCount(const std::string &text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

}  // namespace primservo::testing
