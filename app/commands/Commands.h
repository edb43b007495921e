#pragma once
// The subcommands as functions over parsed options; the tests call these
// directly, the command line (Cli.cpp) only parses into them. simulate and
// run are the loop library's (app/loop/Runs.h) with the terminal's messages.

#include <optional>
#include <ostream>
#include <string>

#include "RunOptions.h"  // SimulateOptions, RunOptions

namespace primservo {

struct LinkageOptions {
  std::string task_path;
  bool json = false;
};

int runLinkage(const LinkageOptions &options);
/// The same, printing its result to `out` (the command line's stdout).
int runLinkage(const LinkageOptions &options, std::ostream &out);
int runSimulate(const SimulateOptions &options);
int runRecorded(const RunOptions &options);

}  // namespace primservo
