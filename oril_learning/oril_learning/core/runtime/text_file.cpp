#include "oril_learning/core/runtime/text_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace oril_learning {

std::optional<std::string> TryReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ReadTextFile(const std::string& path) {
  std::optional<std::string> text = TryReadTextFile(path);
  if (!text) throw std::runtime_error("cannot read '" + path + "'");
  return *std::move(text);
}

}  // namespace oril_learning
