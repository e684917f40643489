// Integrity of the files the learner writes and the arm trusts: a policy
// artifact, a checkpoint. `manifest.json` beside the files lists each one
// with its size and SHA-256, and is written last, so a folder whose export
// was cut short has no (or a stale) manifest. Loaders verify it before they
// read anything else, so a flipped byte, a truncated or missing file never
// reaches the arm or a resumed run. `sha256sum <file>` prints the same
// digests. ROS-free, no LibTorch.
#ifndef ORIL_LEARNING_CORE_RUNTIME_ARTIFACT_MANIFEST_H_
#define ORIL_LEARNING_CORE_RUNTIME_ARTIFACT_MANIFEST_H_

#include <string>
#include <vector>

namespace oril_learning {

constexpr char kManifestFile[] = "manifest.json";

// Lowercase hex SHA-256 of a byte string / of a file's content. The file
// form throws std::runtime_error naming the file when it cannot be read.
std::string Sha256Hex(const std::string& bytes);
std::string FileSha256Hex(const std::string& path);

// Removes `dir`/manifest.json: call before rewriting the files of a folder,
// so an interrupted rewrite is refused rather than half-trusted.
void RemoveManifest(const std::string& dir);

// Writes `dir`/manifest.json for `files` (names inside `dir`), through a
// temporary file renamed into place.
void WriteManifest(const std::string& dir,
                   const std::vector<std::string>& files);

// Checks every file the manifest lists (present, same size, same SHA-256)
// and that each of `required` is listed. Throws std::runtime_error naming
// the folder, the file and what differs; `what` names the folder's role
// ("policy artifact", "checkpoint") in the message.
void VerifyManifest(const std::string& dir,
                    const std::vector<std::string>& required,
                    const std::string& what);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_RUNTIME_ARTIFACT_MANIFEST_H_
