// Reads one YAML map key by key, remembering which keys it knew, so that
// Finish() rejects the rest by name: a typo in a config must fail loudly,
// never fall back to a default. Errors name the source file and the dotted
// key path. Private to the library (src/).
#ifndef ORIL_LEARNING_CORE_CONFIG_YAML_MAP_READER_H_
#define ORIL_LEARNING_CORE_CONFIG_YAML_MAP_READER_H_

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace oril_learning {

class YamlMapReader {
 public:
  // `path`: dotted key of this map ("" = the document); `source`: the file.
  YamlMapReader(const YAML::Node& node, std::string path, std::string source)
      : node_(node), path_(std::move(path)), source_(std::move(source)) {
    if (present() && !node_.IsMap()) {
      throw Error(path_.empty() ? "the document" : "key '" + path_ + "'",
                  "must be a map");
    }
  }

  // Parses `yaml` (throws std::invalid_argument naming `source`).
  static YAML::Node Parse(const std::string& yaml, const std::string& source) {
    try {
      return YAML::Load(yaml);
    } catch (const YAML::Exception& error) {
      throw std::invalid_argument(source + ": not valid YAML (" + error.what() +
                                  ")");
    }
  }

  // Leaves `value` untouched when the key is absent.
  template <typename T>
  void Read(const std::string& key, T* value) {
    known_.insert(key);
    if (!present()) return;
    const YAML::Node entry = node_[key];
    if (!entry) return;
    try {
      *value = entry.as<T>();
    } catch (const YAML::Exception&) {
      throw Error("key '" + Path(key) + "'",
                  "has a value of the wrong type (" + YAML::Dump(entry) + ")");
    }
  }

  // `value` must be one of `names`; stores its index as Enum.
  template <typename Enum>
  void ReadChoice(const std::string& key, const std::vector<std::string>& names,
                  Enum* value) {
    std::string text;
    Read(key, &text);
    if (text.empty()) return;
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == text) {
        *value = static_cast<Enum>(i);
        return;
      }
    }
    std::string expected;
    for (const std::string& name : names) expected += " " + name;
    throw Error("key '" + Path(key) + "'",
                "is '" + text + "', expected one of:" + expected);
  }

  // The nested map under `key` (absent = empty).
  YamlMapReader Child(const std::string& key) {
    known_.insert(key);
    return YamlMapReader(present() ? node_[key] : YAML::Node(), Path(key),
                         source_);
  }

  // The maps of the sequence under `key` (absent = none).
  std::vector<YamlMapReader> Children(const std::string& key) {
    known_.insert(key);
    std::vector<YamlMapReader> items;
    if (!present() || !node_[key]) return items;
    const YAML::Node list = node_[key];
    if (!list.IsSequence())
      throw Error("key '" + Path(key) + "'", "must be a list");
    for (size_t i = 0; i < list.size(); ++i) {
      items.emplace_back(list[i], Path(key) + "[" + std::to_string(i) + "]",
                         source_);
    }
    return items;
  }

  bool Has(const std::string& key) const { return present() && node_[key]; }

  void Finish() const {
    if (!present()) return;
    for (const auto& item : node_) {
      const std::string key = item.first.as<std::string>();
      if (!known_.count(key))
        throw Error("key '" + Path(key) + "'", "is unknown");
    }
  }

  // An error about `key` of this map, for checks done by the caller.
  std::invalid_argument KeyError(const std::string& key,
                                 const std::string& why) const {
    return KeyError(source_, Path(key), why);
  }
  // The same error for the key at dotted `path` of `source`, for checks
  // made after the reading (e.g. across sections).
  static std::invalid_argument KeyError(const std::string& source,
                                        const std::string& path,
                                        const std::string& why) {
    return std::invalid_argument(source + ": key '" + path + "' " + why);
  }

 private:
  bool present() const { return node_ && !node_.IsNull(); }
  std::string Path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  std::invalid_argument Error(const std::string& what,
                              const std::string& why) const {
    return std::invalid_argument(source_ + ": " + what + " " + why);
  }

  YAML::Node node_;
  std::string path_, source_;
  std::set<std::string> known_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_CONFIG_YAML_MAP_READER_H_
