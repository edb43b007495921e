#include "Cli.h"

#include <iostream>
#include <new>
#include <optional>

#include <CLI/CLI.hpp>
#include <gsl/gsl_errno.h>
#include <visp3/core/vpException.h>

#include "Commands.h"
#include "LinkageCommand.h"
#include "QuietStdoutFd.h"
#include "Task.h"

namespace primservo {
namespace {

/// A whole number ≥ `min`, with a message a user can read.
CLI::Validator atLeast(int min) {
  return CLI::Validator(
      [min](std::string &text) -> std::string {
        try {
          size_t used = 0;
          const long value = std::stol(text, &used);
          if (used == text.size() && value >= min) return "";
        } catch (const std::exception &) {
        }
        return "expected a whole number >= " + std::to_string(min) + ", got '" + text + "'";
      },
      "INT>=" + std::to_string(min));
}

/// A message on one line: line breaks and control characters shown as spaces.
std::string oneLine(std::string text) {
  for (char &c : text)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

/// While alive, whatever a library prints on std::cout (ViSP's "Found camera
/// with name", "Excess velocity") goes nowhere: stdout is for results, which
/// go to `results()`, the real stdout.
class ResultsOnlyStdout {
 public:
  ResultsOnlyStdout() : results_(std::cout.rdbuf()) { std::cout.rdbuf(nullptr); }
  ~ResultsOnlyStdout() {
    std::cout.rdbuf(results_.rdbuf());
    std::cout.clear();
  }
  std::ostream &results() { return results_; }

 private:
  std::ostream results_;
};

/// Runs a subcommand: bad input is one line and exit 2, anything unexpected
/// one line and exit 1 — never an exception trace.
template <class Fn> int guarded(Fn &&fn) {
  try {
    return fn();
  } catch (const ConfigError &error) {
    std::cerr << "primservo: error: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument &error) {
    std::cerr << "primservo: error: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc &) {
    std::cerr << "primservo: error: out of memory\n";
    return kExitFailure;
  } catch (const vpException &error) {
    std::cerr << "primservo: ViSP error: " << oneLine(error.getStringMessage()) << "\n";
    return kExitFailure;
  } catch (const std::exception &error) {
    std::cerr << "primservo: error: " << oneLine(error.what()) << "\n";
    return kExitFailure;
  }
}

}  // namespace

int runLinkage(const LinkageOptions &options, std::ostream &out) {
  std::optional<QuietStdoutFd> quiet(std::in_place);  // no library chatter while computing
  const Task task = loadTask(options.task_path);
  const TaskLinkage linkage = computeTaskLinkage(task);
  quiet.reset();
  if (options.json) printLinkageJson(linkage, out);
  else printLinkage(task, linkage, out);
  out.flush();
  return kExitOk;
}

int runLinkage(const LinkageOptions &options) { return runLinkage(options, std::cout); }

int runCli(int argc, char **argv) {
  // GSL's default error handler aborts the process (an SVD that does not
  // converge): with it off, ViSP gets an error code and our checks a
  // non-finite result, which is reported; no input may reach a signal.
  gsl_set_error_handler_off();
  CLI::App app{
      "primservo: visual servoing on geometrical primitives (lines, cylinders, spheres),\n"
      "after Chaumette, Rives and Espiau. Every subcommand reads one task file (YAML).\n"
      "Exit status: 0 success; 2 bad input (one line naming the file and key); 3 the loop\n"
      "stopped with zero velocity (tracking lost, or a non-finite command T_c); 130 / 143\n"
      "interrupted by SIGINT / SIGTERM (zero velocity sent, summary written); 1 anything else.",
      "primservo"};
  app.require_subcommand(1);
  app.footer(
      "\nExamples:\n"
      "  primservo linkage data/tasks/cylinder.yaml            what the task constrains (--json for tools)\n"
      "  primservo simulate data/tasks/cylinder.yaml --out out/cylinder   the paper's Fig. 2 experiment\n"
      "  primservo run task.yaml --images 'seq/image.%04d.png' --out out/seq   your own recording\n"
      "Task file keys and outputs: README.md.");
  app.set_version_flag("--version", "primservo 0.1.0");

  LinkageOptions linkage;
  auto *linkage_cmd = app.add_subcommand(
      "linkage", "Rank, kernel basis and virtual-linkage name of the task at its desired features");
  linkage_cmd->add_option("task", linkage.task_path, "task file (YAML)")->required();
  linkage_cmd->add_flag("--json", linkage.json, "print one JSON object instead of a table");

  SimulateOptions simulate;
  auto *simulate_cmd = app.add_subcommand(
      "simulate", "Closed loop on rendered images: render, track, control, move the camera");
  simulate_cmd->add_option("task", simulate.task_path, "task file (YAML)")->required();
  simulate_cmd->add_option("--out", simulate.out_dir, "output folder for log.csv and summary.json")->required();
  simulate_cmd->add_option("--save-frames", simulate.save_frames,
                           "save every Nth rendered frame as PNG with the tracked primitives drawn (0: none)")
      ->check(atLeast(0));
  simulate_cmd->add_option("--iterations", simulate.iterations, "override control.iterations")->check(atLeast(1));
  simulate_cmd->add_option("--video", simulate.video, "write the annotated frames as a video (needs OpenCV)");
  simulate_cmd->add_flag("--geometric", simulate.geometric,
                         "features from the geometry plus render.feature_noise: no rendering, no tracking (fast sweeps)");
  simulate_cmd->add_flag("--quiet,-q", simulate.quiet, "no progress line");
  simulate_cmd->add_flag("--force", simulate.force,
                         "replace the run already in --out (its log, summary, task copy and frames)");

  RunOptions run;
  auto *run_cmd = app.add_subcommand(
      "run", "Open loop on a recorded sequence: track and log the velocity a robot would be sent");
  run_cmd->add_option("task", run.task_path, "task file (YAML)")->required();
  run_cmd->add_option("--images", run.images, "image sequence pattern (image.%04d.png), a single image, or a video file")->required();
  run_cmd->add_option("--out", run.out_dir, "output folder for log.csv and summary.json")->required();
  run_cmd->add_option("--first", run.first, "first frame index of the sequence");
  run_cmd->add_option("--last", run.last, "last frame index of the sequence");
  run_cmd->add_option("--step", run.step, "frame step")->check(atLeast(1));
  run_cmd->add_option("--save-frames", run.save_frames, "save every Nth frame with the tracked primitives drawn")
      ->check(atLeast(0));
  run_cmd->add_option("--video", run.video, "write the annotated frames as a video (needs OpenCV)");
  run_cmd->add_flag("--skip-missing", run.skip_missing,
                    "go on past a missing numbered frame with a warning (default: exit 2 before processing)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress line");
  run_cmd->add_flag("--force", run.force, "replace the run already in --out (its log, summary, task copy and frames)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp &help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion &version) {
    return app.exit(version);
  } catch (const CLI::ParseError &error) {
    // One line, like every other bad input (CLI11 would add a second one).
    std::cerr << "primservo: error: " << oneLine(error.what()) << " (primservo --help lists the options)\n";
    return kExitBadInput;
  }
  ResultsOnlyStdout stdout_guard;
  if (*linkage_cmd) return guarded([&] { return runLinkage(linkage, stdout_guard.results()); });
  QuietStdoutFd quiet;  // simulate and run print nothing on stdout
  if (*simulate_cmd) return guarded([&] { return runSimulate(simulate); });
  return guarded([&] { return runRecorded(run); });
}

}  // namespace primservo
