#include "oril_learning/core/runtime/text_file.h"

#include <filesystem>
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

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".tmp";
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    if (!out.flush()) {
      throw std::runtime_error("cannot write '" + path + "' (disk full?)");
    }
  }
  std::filesystem::rename(partial, path);
}

}  // namespace oril_learning
