// Writing a small text file so that readers see the old or the new content,
// never half of it: a temporary file beside it, renamed into place.
// ROS-free.
#ifndef ORIL_EPISODES_ATOMIC_FILE_H_
#define ORIL_EPISODES_ATOMIC_FILE_H_

#include <string>

namespace oril_episodes {

// Writes `text` to "<path>.tmp" and renames it to `path`. Throws
// std::runtime_error naming the file (and the reason) on failure; the
// temporary file is removed then.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace oril_episodes

#endif  // ORIL_EPISODES_ATOMIC_FILE_H_
