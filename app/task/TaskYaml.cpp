#include "TaskYaml.h"

#include <cstdio>
#include <set>

#include "Task.h"

namespace primservo {
namespace {

bool isControl(unsigned char c) { return c < 0x20 || c == 0x7f; }

/// Walks every node once (aliases included, counted each time they are met).
class StructureCheck {
 public:
  explicit StructureCheck(const std::string &source) : source_(source) {}

  void walk(const YAML::Node &node, const std::string &path) {
    if (++visited_ > kMaxYamlNodes)
      fail(path, "the document has more than " + std::to_string(kMaxYamlNodes) + " entries (aliases included)");
    checkTag(node, path);
    if (node.IsScalar()) {
      checkText(node.Scalar(), path, "value");
    } else if (node.IsSequence()) {
      if (node.size() > kMaxListLength)
        fail(path, "a list of " + std::to_string(node.size()) + " entries (at most " + std::to_string(kMaxListLength) +
                       ")");
      for (size_t i = 0; i < node.size(); ++i) walk(node[i], path + "[" + std::to_string(i) + "]");
    } else if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto &entry : node) {
        if (!entry.first.IsScalar()) fail(path, "a key must be a plain name, not a list or a map");
        checkTag(entry.first, path);
        const std::string key = entry.first.Scalar();
        const std::string key_path = path.empty() ? printable(key) : path + "." + printable(key);
        checkText(key, key_path, "key");
        if (!seen.insert(key).second) fail(key_path, "duplicate key (each key may appear once)");
        walk(entry.second, key_path);
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string &path, const std::string &message) const {
    throw ConfigError(source_, path, message);
  }
  void checkTag(const YAML::Node &node, const std::string &path) const {
    // "?" plain, "!" quoted, and YAML's own tags (!!str, !!int ...); anything else is a custom tag.
    const std::string &tag = node.Tag();
    if (tag.empty() || tag == "?" || tag == "!" || tag.rfind("tag:yaml.org,2002:", 0) == 0) return;
    fail(path, "custom YAML tag '" + printable(tag) + "' is not supported");
  }
  void checkText(const std::string &text, const std::string &path, const char *what) const {
    if (!isUtf8(text)) fail(path, std::string("the ") + what + " is not valid UTF-8: '" + printable(text) + "'");
    for (unsigned char c : text)
      if (isControl(c)) fail(path, std::string("the ") + what + " holds a control character: '" + printable(text) + "'");
  }

  const std::string &source_;
  size_t visited_ = 0;
};

}  // namespace

bool isUtf8(const std::string &text) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = text[i];
    size_t extra;
    unsigned min;
    if (c < 0x80) { ++i; continue; }
    if ((c & 0xe0) == 0xc0) { extra = 1; min = 0x80; }
    else if ((c & 0xf0) == 0xe0) { extra = 2; min = 0x800; }
    else if ((c & 0xf8) == 0xf0) { extra = 3; min = 0x10000; }
    else return false;
    if (i + extra >= text.size()) return false;
    unsigned code = c & (0x3f >> extra);
    for (size_t k = 1; k <= extra; ++k) {
      const unsigned char next = text[i + k];
      if ((next & 0xc0) != 0x80) return false;
      code = (code << 6) | (next & 0x3f);
    }
    if (code < min || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return false;
    i += extra + 1;
  }
  return true;
}

std::string printable(const std::string &text) {
  std::string out;
  const bool utf8 = isUtf8(text);
  for (unsigned char c : text) {
    if (isControl(c) || (!utf8 && c >= 0x80)) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

YAML::Node loadTaskYaml(const std::string &text, const std::string &source) {
  if (text.size() > kMaxTaskFileBytes)
    throw ConfigError(source, "", "the file is " + std::to_string(text.size()) + " bytes, more than a task file's " +
                                      std::to_string(kMaxTaskFileBytes));
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception &error) {
    throw ConfigError(source, "", "not valid YAML: " + printable(error.what()));
  }
  if (documents.size() > 1)
    throw ConfigError(source, "", "holds " + std::to_string(documents.size()) +
                                      " YAML documents (separated by ---); a task file is one");
  if (documents.empty()) throw ConfigError(source, "", "expected a map of keys at the top level (the file is empty)");
  StructureCheck(source).walk(documents.front(), "");
  return documents.front();
}

}  // namespace primservo
