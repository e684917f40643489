#include "oril_learning/core/training/reward_diagnostics.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>

namespace oril_learning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Mean(const std::vector<float>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

// Pearson correlation; NaN when either series is constant.
double Correlation(const std::vector<float>& a, const std::vector<float>& b) {
  const double mean_a = Mean(a), mean_b = Mean(b);
  double cov = 0.0, var_a = 0.0, var_b = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double da = a[i] - mean_a, db = b[i] - mean_b;
    cov += da * db;
    var_a += da * da;
    var_b += db * db;
  }
  // Constant up to float rounding: no variation to correlate with.
  constexpr double kMinVariance = 1e-12;
  if (var_a < kMinVariance || var_b < kMinVariance) return kNaN;
  return cov / std::sqrt(var_a * var_b);
}

nlohmann::json OrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

}  // namespace

RewardDiagnostics ComputeRewardDiagnostics(
    const std::vector<EpisodeRewards>& episodes) {
  RewardDiagnostics out;
  std::vector<double> good, bad;
  double correlation_sum = 0.0;
  for (const EpisodeRewards& e : episodes) {
    if (e.unlabeled && !e.learned.empty()) {
      if (e.outcome == 1) good.push_back(Mean(e.learned));
      if (e.outcome == 0) bad.push_back(Mean(e.learned));
    }
    if (e.truth.size() == e.learned.size() && e.learned.size() > 1) {
      const double r = Correlation(e.learned, e.truth);
      if (std::isfinite(r)) {
        correlation_sum += r;
        ++out.correlated_episodes;
      }
    }
  }
  out.successes = static_cast<int>(good.size());
  out.failures = static_cast<int>(bad.size());
  if (good.empty() || bad.empty()) {
    out.auc = kNaN;
  } else {
    // Mann-Whitney: the chance that a success outranks a failure, ties
    // counting half. Episodes number in the hundreds: pairs are cheap.
    double wins = 0.0;
    for (const double g : good) {
      for (const double b : bad) wins += g > b ? 1.0 : g == b ? 0.5 : 0.0;
    }
    out.auc = wins / (static_cast<double>(good.size()) * bad.size());
  }
  out.within_episode_correlation =
      out.correlated_episodes > 0 ? correlation_sum / out.correlated_episodes
                                  : kNaN;
  return out;
}

std::string RewardDiagnosticsToJson(const RewardDiagnostics& d) {
  return nlohmann::json(
             {{"note",
               "diagnostic of the learned reward against the simulator's "
               "ground truth; never used for training or model choice"},
              {"auc_unlabeled_success_vs_failure", OrNull(d.auc)},
              {"unlabeled_successes", d.successes},
              {"unlabeled_failures", d.failures},
              {"within_episode_correlation",
               OrNull(d.within_episode_correlation)},
              {"correlated_episodes", d.correlated_episodes}})
      .dump(2);
}

}  // namespace oril_learning
