// Whole-file text reads for run folders and artifacts (atomic writes:
// oril_episodes/atomic_file.h).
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

}  // namespace oril_learning
