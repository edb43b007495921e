#include "ImageFiles.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace primservo {
namespace {

constexpr const char *kPluginName = "libprimservo_image_files.so";

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char *env = std::getenv("PRIMSERVO_IMAGE_FILES")) paths.emplace_back(env);
  Dl_info info;
  if (dladdr(reinterpret_cast<void *>(&imageFiles), &info) && info.dli_fname) {
    std::error_code error;
    const auto here = std::filesystem::canonical(info.dli_fname, error);
    if (!error) paths.push_back((here.parent_path() / kPluginName).string());
  }
#ifdef PRIMSERVO_IMAGE_FILES_PLUGIN
  paths.emplace_back(PRIMSERVO_IMAGE_FILES_PLUGIN);
#endif
  return paths;
}

const ImageFilesApi *load() {
  std::string tried;
  for (const std::string &path : candidates()) {
    if (!std::filesystem::exists(path)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void *handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw std::runtime_error(path + ": cannot load the image-file plugin (" + dlerror() + ")");
    using Entry = const ImageFilesApi *(*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "primservo_image_files_api"));
    if (!entry) throw std::runtime_error(path + ": not primservo's image-file plugin");
    return entry();
  }
  throw std::runtime_error(std::string(kPluginName) + ": image-file plugin not found (looked at " + tried +
                           "; set PRIMSERVO_IMAGE_FILES)");
}

}  // namespace

const ImageFilesApi &imageFiles() {
  static std::once_flag once;
  static const ImageFilesApi *api = nullptr;
  std::call_once(once, [] { api = load(); });
  return *api;
}

}  // namespace primservo
