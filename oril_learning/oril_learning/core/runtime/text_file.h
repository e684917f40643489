// Whole-file text I/O for run folders and artifacts.
#pragma once

#include <optional>
#include <string>

namespace oril_learning {

// The file's bytes; std::runtime_error "cannot read '<path>'" if it cannot
// be opened.
std::string ReadTextFile(const std::string& path);
// The file's bytes, or nullopt if it cannot be opened: for a caller whose
// error says what the file is (a config, a checkpoint, a manifest).
std::optional<std::string> TryReadTextFile(const std::string& path);

// Writes `<path>.tmp`, then renames it to `path`: a crash or a full disk
// never leaves a half-written file under the real name. Throws
// std::runtime_error naming `path`.
void WriteTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace oril_learning
