// Scripted agents: expert success rate over 50 seeds per task (reported and
// at least 80%), the random agent almost never succeeds, the source strings.
#include "oril_sim_bridge/scripted_agents.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

namespace oril_sim_bridge {
namespace {

constexpr int kSeeds = 50;
constexpr double kMinExpertSuccess = 0.8;

struct Rate {
  int successes = 0;
  long rewarded = 0;
};

// Runs `source` on `seeds` seeds of every task, two tasks at a time.
std::vector<Rate> RunAll(const std::string& source, int seeds) {
  const auto& tasks = AllTasks();
  std::vector<Rate> rates(tasks.size());
  auto work = [&](std::size_t first) {
    Simulator sim;
    for (std::size_t t = first; t < tasks.size(); t += 2) {
      for (int seed = 0; seed < seeds; ++seed) {
        auto agent = MakeScriptedAgent(source);
        rates[t].rewarded += RunEpisode(sim, *agent, tasks[t], 1000 + seed);
        rates[t].successes += sim.Succeeded() ? 1 : 0;
      }
    }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  return rates;
}

TEST(Agents, ExpertSucceedsOnAtLeast80PercentOf50SeedsPerTask) {
  const auto rates = RunAll("scripted/expert", kSeeds);
  for (std::size_t t = 0; t < rates.size(); ++t) {
    const double rate = static_cast<double>(rates[t].successes) / kSeeds;
    std::printf("[ expert   ] %-9s success %2d/%d (%.0f%%), mean return %.1f\n",
                TaskName(AllTasks()[t]).c_str(), rates[t].successes, kSeeds,
                100 * rate, static_cast<double>(rates[t].rewarded) / kSeeds);
    EXPECT_GE(rate, kMinExpertSuccess) << TaskName(AllTasks()[t]);
  }
}

TEST(Agents, RandomAgentAlmostNeverSucceeds) {
  const int seeds = 10;
  const auto rates = RunAll("scripted/random", seeds);
  for (std::size_t t = 0; t < rates.size(); ++t) {
    std::printf("[ random   ] %-9s success %d/%d\n",
                TaskName(AllTasks()[t]).c_str(), rates[t].successes, seeds);
    EXPECT_LE(rates[t].successes, 1) << TaskName(AllTasks()[t]);
  }
}

TEST(Agents, OtherTaskAgentDoesNotSolveTheTask) {
  const int seeds = 5;
  const auto rates = RunAll("scripted/other_task", seeds);
  for (std::size_t t = 0; t < rates.size(); ++t) {
    EXPECT_EQ(rates[t].successes, 0) << TaskName(AllTasks()[t]);
  }
}

TEST(Agents, SourcesParse) {
  for (const char* source :
       {"scripted/expert", "scripted/noisy_0.5", "scripted/noisy_1",
        "scripted/other_task", "scripted/random"}) {
    EXPECT_TRUE(IsScriptedSource(source)) << source;
  }
  for (const char* source :
       {"policy/oril", "scripted/noisy_", "scripted/noisy_2",
        "scripted/noisy_0.5x", "teleop"}) {
    EXPECT_FALSE(IsScriptedSource(source)) << source;
  }
  try {
    MakeScriptedAgent("scripted/wizard");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("scripted/wizard"),
              std::string::npos);
  }
}

TEST(Agents, ExpertActionsStayWithinTheLimits) {
  Simulator sim;
  for (const char* source :
       {"scripted/expert", "scripted/noisy_1", "scripted/random"}) {
    auto agent = MakeScriptedAgent(source);
    sim.Reset(Task::kBox, 5);
    agent->Reset(Task::kBox, 5);
    for (int i = 0; i < 100; ++i) {
      const JointVector a = agent->Act(sim.Observe());
      for (int j = 0; j < kNumJoints; ++j) {
        EXPECT_LE(std::abs(a[j]), kVelocityLimits[j] + 1e-9) << source;
      }
      sim.Step(a);
    }
  }
}

}  // namespace
}  // namespace oril_sim_bridge

#include "oril_sim_bridge/episode_plan.h"

namespace oril_sim_bridge {
namespace {

TEST(EpisodePlan, MixCountsAndShuffleAreDeterministic) {
  const std::map<std::string, double> mix = {{"scripted/expert", 0.25},
                                             {"scripted/noisy_0.5", 0.5},
                                             {"scripted/random", 0.25}};
  const auto plan = PlanSources(mix, 8, 3);
  ASSERT_EQ(plan.size(), 8u);
  EXPECT_EQ(std::count(plan.begin(), plan.end(), "scripted/expert"), 2);
  EXPECT_EQ(std::count(plan.begin(), plan.end(), "scripted/noisy_0.5"), 4);
  EXPECT_EQ(plan, PlanSources(mix, 8, 3));
  // Rounding: 3 episodes over 3 equal sources, one each.
  const auto thirds = PlanSources({{"a", 1}, {"b", 1}, {"c", 1}}, 3, 0);
  EXPECT_EQ(std::count(thirds.begin(), thirds.end(), "b"), 1);
  EXPECT_THROW(PlanSources({}, 3, 0), std::invalid_argument);
  EXPECT_THROW(PlanSources({{"a", -1}}, 3, 0), std::invalid_argument);
}

TEST(EpisodePlan, EpisodeIdsCarryTheSeed) {
  const std::string id = MakeEpisodeId("box", "20261213T153000", 7, 4242);
  EXPECT_EQ(id, "box_20261213T153000_00007_s4242");
  EXPECT_EQ(SeedOfEpisodeId(id), 4242u);
  EXPECT_EQ(SeedOfEpisodeId("teleop-42"), SeedOfEpisodeId("teleop-42"));
}

}  // namespace
}  // namespace oril_sim_bridge
