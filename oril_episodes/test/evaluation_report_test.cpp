// The evaluation report: statistics against hand-computed values, the
// reward tally's windows, and the files it writes.
#include "oril_episodes/evaluation_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace oril_episodes {
namespace {

EpisodeResult Result(int index, const std::string& source, double ret,
                     bool success, int length = 100) {
  EpisodeResult r;
  r.index = index;
  r.episode_id =
      "lift_run_" + std::to_string(index) + "_s" + std::to_string(10 + index);
  r.task = "lift";
  r.source = source;
  r.seed = static_cast<std::uint32_t>(10 + index);
  r.length = length;
  r.episode_return = ret;
  r.success = success;
  return r;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EvaluationReport, StatisticsMatchHandComputedValues) {
  // Returns 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sample
  // variance 32 / 7.
  const std::vector<double> returns = {2, 4, 4, 4, 5, 5, 7, 9};
  std::vector<EpisodeResult> results;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    results.push_back(Result(static_cast<int>(i), "policy/oril", returns[i],
                             i % 2 == 0, 100 + static_cast<int>(i)));
  }
  const ReportStatistics s = Summarize(results);
  EXPECT_EQ(s.episodes, 8);
  EXPECT_EQ(s.successes, 4);
  EXPECT_DOUBLE_EQ(s.return_mean, 5.0);
  EXPECT_DOUBLE_EQ(s.return_std, std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(s.return_min, 2.0);
  EXPECT_DOUBLE_EQ(s.return_max, 9.0);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.length_mean, 103.5);
}

TEST(EvaluationReport, EdgeCasesHaveNoNaN) {
  const ReportStatistics none = Summarize({});
  EXPECT_EQ(none.episodes, 0);
  EXPECT_EQ(none.return_mean, 0.0);
  EXPECT_EQ(none.success_rate, 0.0);
  const ReportStatistics one = Summarize({Result(0, "a", 7, true)});
  EXPECT_EQ(one.return_std, 0.0);
  EXPECT_EQ(one.return_mean, 7.0);
  EXPECT_EQ(one.success_rate, 1.0);
}

TEST(EvaluationReport, SummarizesPerSource) {
  const auto by_source =
      SummarizeBySource({Result(0, "scripted/expert", 60, true),
                         Result(1, "scripted/random", 0, false),
                         Result(2, "scripted/expert", 40, true)});
  ASSERT_EQ(by_source.size(), 2u);
  EXPECT_EQ(by_source.at("scripted/expert").episodes, 2);
  EXPECT_DOUBLE_EQ(by_source.at("scripted/expert").return_mean, 50.0);
  EXPECT_DOUBLE_EQ(by_source.at("scripted/random").success_rate, 0.0);
}

TEST(RewardTally, CountsEachStampOnceWithinItsWindow) {
  RewardTally tally;
  // Episode 1: stamps 10..14, rewards on 13 and 14; 12 published twice.
  for (std::int64_t t = 10; t < 15; ++t) tally.Add(t, t >= 13 ? 1.0 : 0.0);
  tally.Add(12, 0.0);
  tally.Add(13, 1.0);
  // A step of the next episode already arrived.
  tally.Add(15, 1.0);
  EXPECT_EQ(tally.CountIn(10, 15), 5);
  const auto [sum, count] = tally.Take(10, 15);
  EXPECT_DOUBLE_EQ(sum, 2.0);
  EXPECT_EQ(count, 5);
  // Episode 1 is forgotten, the next episode's step is kept.
  EXPECT_EQ(tally.CountIn(0, 15), 0);
  EXPECT_EQ(tally.CountIn(15, 20), 1);
  EXPECT_EQ(tally.Take(20, 10).second, 0);  // empty window
}

TEST(EvaluationReport, CsvHasOneRowPerEpisodeAndQuotesFields) {
  const std::string csv = EpisodesCsv({Result(0, "policy/oril", 12.5, true),
                                       Result(1, "odd,source", 0, false, 80)});
  EXPECT_EQ(csv,
            "index,episode_id,task,source,seed,length,return,success\n"
            "0,lift_run_0_s10,lift,policy/oril,10,100,12.5,1\n"
            "1,lift_run_1_s11,lift,\"odd,source\",11,80,0,0\n");
}

TEST(EvaluationReport, SummaryLineNamesEverything) {
  ReportInfo info{"policy/oril", "lift", 100, 150};
  const std::string line =
      SummaryLine(info, Summarize({Result(0, "policy/oril", 10, true),
                                   Result(1, "policy/oril", 20, false)}));
  EXPECT_EQ(line,
            "policy/oril on lift: 2 episodes, return 15.00 +/- 7.07 (10 .. "
            "20), success 1/2 (0.50), mean length 100.0 steps");
}

TEST(EvaluationReport, WritesCsvAndJsonIntoANewFolder) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("oril_report_test_" + std::to_string(::getpid())) / "nested";
  std::filesystem::remove_all(dir.parent_path());
  ReportInfo info{"policy/bc_all", "lift", 100000, 150};
  WriteReport(dir.string(), info,
              {Result(0, "policy/bc_all", 3, false),
               Result(1, "policy/bc_all", 5, true)});
  const auto json = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  EXPECT_EQ(json["label"], "policy/bc_all");
  EXPECT_EQ(json["task"], "lift");
  EXPECT_EQ(json["base_seed"], 100000);
  EXPECT_EQ(json["episode_length"], 150);
  EXPECT_EQ(json["episodes"], 2);
  EXPECT_EQ(json["successes"], 1);
  EXPECT_DOUBLE_EQ(json["return_mean"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(json["return_std"].get<double>(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(json["success_rate"].get<double>(), 0.5);
  EXPECT_EQ(json["by_source"]["policy/bc_all"]["episodes"], 2);
  const std::string csv = ReadFile(dir / "episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.tmp"));
  std::filesystem::remove_all(dir.parent_path());
}

TEST(EvaluationReport, UnknownReturnsOfARealArmAreNanAndNull) {
  const double unknown = std::nan("");
  const std::vector<EpisodeResult> results = {
      Result(0, "policy/oril", unknown, true),
      Result(1, "policy/oril", unknown, false)};
  const ReportStatistics stats = Summarize(results);
  EXPECT_EQ(stats.successes, 1);
  EXPECT_TRUE(std::isnan(stats.return_mean));
  const auto json = nlohmann::json::parse(
      SummaryJson(ReportInfo{"policy/oril", "reach", 0, 0}, results));
  EXPECT_TRUE(json["return_mean"].is_null());
  EXPECT_EQ(json["successes"], 1);
  EXPECT_NE(EpisodesCsv(results).find(",nan,1\n"), std::string::npos);
  EXPECT_NE(SummaryLine(ReportInfo{"policy/oril", "reach", 0, 0}, stats)
                .find("return unknown, success 1/2"),
            std::string::npos);
}

TEST(EvaluationReport, UnwritableFolderThrowsNamingIt) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("oril_report_file_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a folder";
  try {
    WriteReport((file / "report").string(), ReportInfo{}, {});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos)
        << error.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace oril_episodes
