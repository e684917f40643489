// The episode runner's options: what they default to and what is refused.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "oril_sim_bridge/episode_runner.h"

namespace oril_sim_bridge {
namespace {

TEST(RunnerOptions, TheReportLabelNamesTheMixSourcesThatRun) {
  RunnerOptions o;
  o.mix = {{"scripted/expert", 0.5},
           {"scripted/noisy", 0.5},
           {"scripted/random", 0.0}};
  CompleteRunnerOptions(&o);
  EXPECT_EQ(o.report_label, "scripted/expert+scripted/noisy");
  RunnerOptions named;
  named.report_label = "ORIL_P";
  CompleteRunnerOptions(&named);
  EXPECT_EQ(named.report_label, "ORIL_P");
}

TEST(RunnerOptions, BadValuesAreRefusedNamingTheParameter) {
  RunnerOptions none;
  none.episodes = 0;
  try {
    CompleteRunnerOptions(&none);
    FAIL() << "0 episodes accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("~episodes"), std::string::npos);
  }
  RunnerOptions nan;
  nan.recorder_ack_timeout = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CompleteRunnerOptions(&nan), std::invalid_argument);
}

}  // namespace
}  // namespace oril_sim_bridge
