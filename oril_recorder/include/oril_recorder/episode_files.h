// Where an episode's files live: <dir>/<episode_id>.bag and its summary.
// Episode ids come from the network (EpisodeEvent.episode_id), so they are
// checked before they become file names. ROS-free.
#ifndef ORIL_RECORDER_EPISODE_FILES_H_
#define ORIL_RECORDER_EPISODE_FILES_H_

#include <stdexcept>
#include <string>
#include <vector>

namespace oril_recorder {

// Thrown for an episode id that cannot be a file name.
class InvalidEpisodeId : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws InvalidEpisodeId unless `id` is 1..200 characters of letters,
// digits, '_', '-' and '.', and neither starts with '.' nor ends with
// ".active" (rosbag's marker of a bag still being written).
void CheckEpisodeId(const std::string& id);

// <dir>/<id>.bag, after CheckEpisodeId.
std::string EpisodeBagPath(const std::string& dir, const std::string& id);

// <dir>/<id>.yaml: the episode summary written next to the bag.
std::string EpisodeSummaryPath(const std::string& dir, const std::string& id);

// <dir>/<id>.bag.active: the bag while it is being written (as rosbag
// names it); renamed to <id>.bag once closed.
std::string ActiveBagPath(const std::string& dir, const std::string& id);

// Paths of every "*.bag.active" file directly in `dir`, sorted; empty when
// `dir` does not exist.
std::vector<std::string> FindActiveBags(const std::string& dir);

// Paths of every "*.bag" file directly in `dir`, sorted.
std::vector<std::string> FindBags(const std::string& dir);

// "ep_3" for ".../ep_3.bag" or ".../ep_3.bag.active".
std::string EpisodeIdOfBag(const std::string& path);

// Directory part of a file path ("." when there is none).
std::string DirectoryOf(const std::string& path);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_FILES_H_
