#include "OutputFolder.h"

#include <filesystem>
#include <regex>
#include <stdexcept>

namespace primservo {
namespace {

namespace fs = std::filesystem;

const char *const kRunFiles[] = {"log.csv", "summary.json", "summary.json.partial", "task.yaml"};

}  // namespace

void prepareOutputFolder(const std::string &out_dir, bool force) {
  std::error_code error;
  const fs::path dir(out_dir);
  if (!fs::exists(dir, error)) return;
  if (!fs::is_directory(dir, error)) throw std::invalid_argument("--out " + out_dir + ": not a folder");
  const bool holds_run = fs::exists(dir / "log.csv", error) || fs::exists(dir / "summary.json", error);
  if (!holds_run) return;
  if (!force)
    throw std::invalid_argument("--out " + out_dir +
                                ": the folder holds another run (log.csv, summary.json); give another folder, or "
                                "--force to replace that run");
  for (const char *name : kRunFiles) fs::remove(dir / name, error);
  const fs::path frames = dir / "frames";
  if (fs::is_directory(frames, error)) {
    static const std::regex frame_name(R"(frame\.\d+\.png)");
    for (const auto &entry : fs::directory_iterator(frames, error))
      if (std::regex_match(entry.path().filename().string(), frame_name)) fs::remove(entry.path(), error);
    fs::remove(frames, error);  // only when it is empty now
  }
}

}  // namespace primservo
