// One walk over a config's keys for both directions: a config's key table
// (e.g. VisitAgentKeys in config.cpp) calls Key / Choice / Section on a
// KeyReader (YAML -> struct, unknown keys rejected) or on a KeyWriter
// (struct -> YAML), so each field is named once. Private to the library.
#ifndef ORIL_LEARNING_CORE_CONFIG_CONFIG_KEYS_H_
#define ORIL_LEARNING_CORE_CONFIG_CONFIG_KEYS_H_

#include <yaml-cpp/yaml.h>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "oril_learning/core/config/yaml_map_reader.h"

namespace oril_learning {

// Reads each key into its field (absent keys keep their values); Finish()
// then rejects the keys no one asked for. Checks of the values belong to
// the caller, after the walk.
class KeyReader {
 public:
  static constexpr bool kReads = true;
  explicit KeyReader(YamlMapReader map) : map_(std::move(map)) {}

  template <typename T>
  void Key(const char* key, T& value) {
    map_.Read(key, &value);
  }
  // `value` is the index of its text in `names`.
  template <typename Enum>
  void Choice(const char* key, const std::vector<std::string>& names,
              Enum& value) {
    map_.ReadChoice(key, names, &value);
  }
  // A nested map: `body(keys)` with a KeyReader of it.
  template <typename Body>
  void Section(const char* key, Body&& body) {
    KeyReader child(map_.Child(key));
    body(child);
    child.Finish();
  }
  // Written as a flow map ({a: 1, b: 2}); read as any map.
  template <typename Body>
  void FlowSection(const char* key, Body&& body) {
    Section(key, std::forward<Body>(body));
  }
  // A list of maps: `body(keys, item)` for each item. A present key
  // replaces the list; an absent one keeps it.
  template <typename T, typename Body>
  void List(const char* key, std::vector<T>& items, Body&& body) {
    const bool present = map_.Has(key);
    std::vector<T> read;
    for (YamlMapReader item_map : map_.Children(key)) {
      KeyReader child(std::move(item_map));
      T item;
      body(child, item);
      child.Finish();
      read.push_back(std::move(item));
    }
    if (present) items = std::move(read);
  }
  void Finish() const { map_.Finish(); }

 private:
  YamlMapReader map_;
};

// Writes each key with its field's value, lists in flow style.
class KeyWriter {
 public:
  static constexpr bool kReads = false;
  explicit KeyWriter(YAML::Emitter* out) : out_(*out) {}

  template <typename T>
  void Key(const char* key, const T& value) {
    out_ << YAML::Key << key << YAML::Value;
    if constexpr (IsVector<T>::value) out_ << YAML::Flow;
    out_ << value;
  }
  template <typename Enum>
  void Choice(const char* key, const std::vector<std::string>& names,
              const Enum& value) {
    out_ << YAML::Key << key << YAML::Value
         << names[static_cast<size_t>(value)];
  }
  template <typename Body>
  void Section(const char* key, Body&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body(*this);
    out_ << YAML::EndMap;
  }
  template <typename Body>
  void FlowSection(const char* key, Body&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
    body(*this);
    out_ << YAML::EndMap;
  }
  // Each item as a flow map.
  template <typename T, typename Body>
  void List(const char* key, const std::vector<T>& items, Body&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (const T& item : items) {
      out_ << YAML::Flow << YAML::BeginMap;
      body(*this, item);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

 private:
  template <typename T>
  struct IsVector : std::false_type {};
  template <typename T>
  struct IsVector<std::vector<T>> : std::true_type {};

  YAML::Emitter& out_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_CONFIG_CONFIG_KEYS_H_
