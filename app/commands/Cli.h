#pragma once
// The primservo command line: a table of subcommands, each a thin parser over
// a function that the tests call directly.

namespace primservo {

/// Exit statuses of every subcommand (ARCHITECTURE.md).
enum ExitStatus { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitTrackingLost = 3 };

int runCli(int argc, char **argv);

}  // namespace primservo
