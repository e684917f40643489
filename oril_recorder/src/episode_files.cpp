#include "oril_recorder/episode_files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace oril_recorder {
namespace {

constexpr size_t kMaxEpisodeIdLength = 200;
constexpr char kActiveSuffix[] = ".active";
constexpr char kBagSuffix[] = ".bag";

std::vector<std::string> FilesEndingWith(const std::string& dir,
                                         const std::string& suffix) {
  std::vector<std::string> paths;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(error) && name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      paths.push_back(entry.path().string());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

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

std::string ActiveBagPath(const std::string& dir, const std::string& id) {
  return EpisodeBagPath(dir, id) + kActiveSuffix;
}

std::vector<std::string> FindActiveBags(const std::string& dir) {
  return FilesEndingWith(dir, std::string(kBagSuffix) + kActiveSuffix);
}

std::vector<std::string> FindBags(const std::string& dir) {
  return FilesEndingWith(dir, kBagSuffix);
}

std::string EpisodeIdOfBag(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  if (EndsWith(name, kActiveSuffix)) {
    name.resize(name.size() - std::string(kActiveSuffix).size());
  }
  if (EndsWith(name, kBagSuffix)) {
    name.resize(name.size() - std::string(kBagSuffix).size());
  }
  return name;
}

std::string DirectoryOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

}  // namespace oril_recorder
