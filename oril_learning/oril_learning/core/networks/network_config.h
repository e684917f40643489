// Sizes of the learner's networks and their presets, without LibTorch
// headers (configs and the ROS layer include this, not networks.h).
#ifndef ORIL_LEARNING_CORE_NETWORKS_NETWORK_CONFIG_H_
#define ORIL_LEARNING_CORE_NETWORKS_NETWORK_CONFIG_H_

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace oril_learning {

// The policy's deterministic action: the mean of the most likely component
// (the paper's) or the mean of the whole mixture.
enum class DeterministicAction { kMode, kMean };

// How the image encoder turns its last feature map into features: flatten
// it into a Linear (IMPALA's), or take each channel's expected image
// position under a softmax over its map (spatial softmax, Levine et al.
// 2016: 2 x channels coordinates in [-1, 1]) into the Linear.
enum class ImageHead { kFlatten, kSpatialSoftmax };

// The names of each choice as configs and artifacts spell them, in enum
// order.
inline const std::vector<std::string> kDeterministicActionNames{"mode", "mean"};
inline const std::vector<std::string> kImageHeadNames{"flatten",
                                                      "spatial_softmax"};

// Sizes of all networks and the policy head's settings. Defaults = the
// `cpu` preset.
struct NetworkConfig {
  int64_t state_embedding = 64;  // proprio/state encoder output [units]
  std::vector<int64_t> cnn_channels{16, 32, 32};  // IMPALA stages
  int64_t image_embedding = 64;  // image encoder output [units]
  ImageHead image_head = ImageHead::kFlatten;
  int64_t torso_width = 256;       // residual MLP width [units]
  int64_t torso_blocks = 2;        // residual blocks
  int64_t mixture_components = 5;  // GMM policy components
  // GMM scale floor [normalised action: 1 = one standard deviation of the
  // data's actions]. 1e-3 let the likelihood fit the resting steps of a
  // mostly resting arm with tiny scales (the means' gradient goes as
  // 1 / sigma^2) and ignore the moving ones: no imitation in closed loop
  // (oril_learning/doc/design_notes.md, "Policy head").
  double min_scale = 1.0;
  // beta-NLL (Seitzer et al. 2022): each sample's log-likelihood weighted
  // by its variance under the mixture to the power beta, without gradient;
  // 0 = plain maximum likelihood, 1 = the means learn as under squared error.
  double nll_beta = 0.0;
  DeterministicAction deterministic_action = DeterministicAction::kMode;
  int64_t atoms = 51;    // categorical critic atoms
  double v_min = 0.0;    // critic support lower bound [return]
  double v_max = 100.0;  // critic support upper bound [return]

  bool operator==(const NetworkConfig& other) const;
};

// Every field of NetworkConfig, named once, in file order: the config's
// YAML keys, ==, the policy artifact and the checkpoint signature walk this
// table, so a new field is added here and nowhere else.
template <typename T>
struct NetworkField {
  const char* name;
  T NetworkConfig::*member;
  // Written into the policy artifact (false: a training-only setting).
  bool in_policy = true;
};
// A field with named values (`names`, in enum order). Choices are not in
// the checkpoint signature: the weights do not depend on them (an image
// head that does is named there apart).
template <typename Enum>
struct NetworkChoice {
  const char* name;
  Enum NetworkConfig::*member;
  const std::vector<std::string>* names;
};

template <typename Visitor>
void ForEachNetworkField(Visitor&& visit) {
  using N = NetworkConfig;
  visit(NetworkField<int64_t>{"state_embedding", &N::state_embedding});
  visit(NetworkField<std::vector<int64_t>>{"cnn_channels", &N::cnn_channels});
  visit(NetworkField<int64_t>{"image_embedding", &N::image_embedding});
  visit(
      NetworkChoice<ImageHead>{"image_head", &N::image_head, &kImageHeadNames});
  visit(NetworkField<int64_t>{"torso_width", &N::torso_width});
  visit(NetworkField<int64_t>{"torso_blocks", &N::torso_blocks});
  visit(NetworkField<int64_t>{"mixture_components", &N::mixture_components});
  visit(NetworkField<double>{"min_scale", &N::min_scale});
  visit(NetworkField<double>{"nll_beta", &N::nll_beta, /*in_policy=*/false});
  visit(NetworkChoice<DeterministicAction>{"deterministic_action",
                                           &N::deterministic_action,
                                           &kDeterministicActionNames});
  visit(NetworkField<int64_t>{"atoms", &N::atoms});
  visit(NetworkField<double>{"v_min", &N::v_min});
  visit(NetworkField<double>{"v_max", &N::v_max});
}

template <typename F>
struct IsNetworkChoice : std::false_type {};
template <typename Enum>
struct IsNetworkChoice<NetworkChoice<Enum>> : std::true_type {};

// "cpu" (width 256, 2 blocks; the default on this machine) or "paper"
// (width 1024, 4 blocks, 256-wide embeddings). Throws std::invalid_argument
// naming `parameter` for other names.
NetworkConfig NetworkPreset(const std::string& name,
                            const std::string& parameter = "network.preset");

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_NETWORK_CONFIG_H_
