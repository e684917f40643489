#include "oril_sim_bridge/episode_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <stdexcept>

namespace oril_sim_bridge {

std::vector<std::string> PlanSources(const std::map<std::string, double>& mix,
                                     int episodes, std::uint32_t seed) {
  if (mix.empty()) throw std::invalid_argument("the source mix is empty");
  double total = 0;
  for (const auto& [source, fraction] : mix) {
    if (!std::isfinite(fraction) || fraction < 0) {
      throw std::invalid_argument("mix fraction of '" + source +
                                  "' must be finite and >= 0");
    }
    total += fraction;
  }
  if (total <= 0) throw std::invalid_argument("mix fractions sum to zero");
  std::vector<std::pair<double, std::string>> remainders;
  std::vector<std::string> sources;
  for (const auto& [source, fraction] : mix) {
    const double exact = episodes * fraction / total;
    const int count = static_cast<int>(std::floor(exact));
    sources.insert(sources.end(), count, source);
    remainders.emplace_back(exact - count, source);
  }
  std::stable_sort(
      remainders.begin(), remainders.end(),
      [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; static_cast<int>(sources.size()) < episodes; ++i) {
    sources.push_back(remainders[i % remainders.size()].second);
  }
  std::mt19937 rng(seed);
  for (std::size_t i = sources.size(); i > 1; --i) {
    std::swap(sources[i - 1], sources[rng() % i]);
  }
  return sources;
}

std::string MakeEpisodeId(const std::string& task, const std::string& run,
                          int index, std::uint32_t seed) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%05d_s%u", index, seed);
  return task + "_" + run + "_" + buffer;
}

std::uint32_t SeedOfEpisodeId(const std::string& episode_id) {
  const auto at = episode_id.rfind("_s");
  if (at != std::string::npos && at + 2 < episode_id.size()) {
    const std::string digits = episode_id.substr(at + 2);
    if (std::all_of(digits.begin(), digits.end(), ::isdigit) &&
        digits.size() < 11) {
      const unsigned long value = std::stoul(digits);
      if (value <= 0xffffffffUL) return static_cast<std::uint32_t>(value);
    }
  }
  std::uint32_t hash = 2166136261u;  // FNV-1a
  for (char c : episode_id)
    hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
  return hash;
}

}  // namespace oril_sim_bridge
