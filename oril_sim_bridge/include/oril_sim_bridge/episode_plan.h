// The episode runner's plan: which source acts in which episode, and the
// episode ids the bridge hands out. ROS-free.
#ifndef ORIL_SIM_BRIDGE_EPISODE_PLAN_H_
#define ORIL_SIM_BRIDGE_EPISODE_PLAN_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace oril_sim_bridge {

// `episodes` sources drawn to match the mix fractions (normalised; counts by
// largest remainder), in an order shuffled by `seed`. Throws
// std::invalid_argument on an empty mix or a negative / non-finite fraction.
std::vector<std::string> PlanSources(const std::map<std::string, double>& mix,
                                     int episodes, std::uint32_t seed);

// "<task>_<run>_<index, 5 digits>_s<seed>"; `run` tells runs apart.
std::string MakeEpisodeId(const std::string& task, const std::string& run,
                          int index, std::uint32_t seed);
// The seed of an id made by MakeEpisodeId, or a hash of the id otherwise.
std::uint32_t SeedOfEpisodeId(const std::string& episode_id);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_EPISODE_PLAN_H_
