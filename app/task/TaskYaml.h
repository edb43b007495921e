#pragma once
// The YAML of a task file, checked for what yaml-cpp lets through silently
// before any key is read: a second document, a duplicated key (the first
// value would win), a custom tag, a key that is not a plain name (a list, a
// map, a control character), text that is not UTF-8, lists and files too
// large for a task (bounded work), aliases that multiply the document.

#include <string>

#include <yaml-cpp/yaml.h>

namespace primservo {

/// Limits of a task file (README, "Task files").
constexpr size_t kMaxTaskFileBytes = 256 * 1024;
constexpr size_t kMaxListLength = 10000;
constexpr size_t kMaxYamlNodes = 200000;

/// Parses `text` as one YAML document and checks its structure; throws
/// ConfigError naming `source` and the key path of the first problem.
YAML::Node loadTaskYaml(const std::string &text, const std::string &source);

/// `text` with control characters and bytes that are not UTF-8 shown as \xNN,
/// so that a message stays on one line.
std::string printable(const std::string &text);

/// True when `text` is valid UTF-8.
bool isUtf8(const std::string &text);

}  // namespace primservo
