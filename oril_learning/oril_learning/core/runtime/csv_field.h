// One CSV field as RFC 4180 writes it: quoted (quotes doubled) when it holds
// a separator, a quote or a line break; as is otherwise. Every CSV file
// oril_learning writes goes through it for free text (episode ids,
// sources). oril_sim_bridge's evaluation report keeps its own copy until
// the packages share a layer below both (issue #17).
#ifndef ORIL_LEARNING_CORE_RUNTIME_CSV_FIELD_H_
#define ORIL_LEARNING_CORE_RUNTIME_CSV_FIELD_H_

#include <string>

namespace oril_learning {

inline std::string CsvField(const std::string& value) {
  if (value.find_first_of(",\"\n\r") == std::string::npos) return value;
  std::string quoted = "\"";
  for (const char c : value) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_RUNTIME_CSV_FIELD_H_
