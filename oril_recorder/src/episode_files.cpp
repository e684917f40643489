#include "oril_recorder/episode_files.h"

#include <cctype>

namespace oril_recorder {
namespace {

constexpr size_t kMaxEpisodeIdLength = 200;
constexpr char kActiveSuffix[] = ".active";

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string JoinPath(const std::string& dir, const std::string& file) {
  if (dir.empty()) return file;
  return dir.back() == '/' ? dir + file : dir + "/" + file;
}

}  // namespace

void CheckEpisodeId(const std::string& id) {
  if (id.empty()) throw InvalidEpisodeId("episode id is empty");
  if (id.size() > kMaxEpisodeIdLength) {
    throw InvalidEpisodeId("episode id '" + id.substr(0, 40) +
                           "...' is longer than " +
                           std::to_string(kMaxEpisodeIdLength) + " characters");
  }
  for (const char c : id) {
    const bool allowed = std::isalnum(static_cast<unsigned char>(c)) ||
                         c == '_' || c == '-' || c == '.';
    if (!allowed) {
      throw InvalidEpisodeId("episode id '" + id + "' contains '" +
                             std::string(1, c) +
                             "'; allowed: letters, digits, '_', '-', '.'");
    }
  }
  if (id.front() == '.') {
    throw InvalidEpisodeId("episode id '" + id + "' starts with '.'");
  }
  if (EndsWith(id, kActiveSuffix)) {
    throw InvalidEpisodeId("episode id '" + id + "' ends with '.active'");
  }
}

std::string EpisodeBagPath(const std::string& dir, const std::string& id) {
  CheckEpisodeId(id);
  return JoinPath(dir, id + ".bag");
}

std::string EpisodeSummaryPath(const std::string& dir, const std::string& id) {
  CheckEpisodeId(id);
  return JoinPath(dir, id + ".yaml");
}

}  // namespace oril_recorder
