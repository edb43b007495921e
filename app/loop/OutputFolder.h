#pragma once
// The --out folder of simulate and run. A folder that holds another run
// (log.csv or summary.json) is refused, so that old frames and plots never
// sit beside a new log, unless `force`: then that run's own files (log.csv,
// summary.json, task.yaml, frames/frame.*.png) are removed first; other files
// are left alone.

#include <string>

namespace primservo {

/// Throws std::invalid_argument naming --out when the folder holds a run and
/// `force` is false.
void prepareOutputFolder(const std::string &out_dir, bool force);

}  // namespace primservo
