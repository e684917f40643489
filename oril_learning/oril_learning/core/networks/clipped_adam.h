// The optimiser step of every agent: Adam after a global gradient-norm clip,
// fused into one pass over each parameter on the CPU (README.md,
// "Benchmark"). ROS-free.
//
// LibTorch's clip_grad_norm_ + Adam::step() is ~12 element-wise ATen ops
// per parameter tensor, each a full pass through memory: with the cpu
// preset's ~0.9 M parameters that was a quarter of a state update. This
// does the same arithmetic (torch's clip rule, torch's Adam) reading and
// writing each element once. It is an Adam: its state, checkpoints and
// options are LibTorch's, so checkpoints of either load into the other.
// Results equal LibTorch's up to float rounding (clipping_adam_test).
#ifndef ORIL_LEARNING_CORE_NETWORKS_CLIPPED_ADAM_H_
#define ORIL_LEARNING_CORE_NETWORKS_CLIPPED_ADAM_H_

#include <torch/optim/adam.h>

#include <vector>

namespace oril_learning {

class ClippedAdam : public torch::optim::Adam {
 public:
  // `max_norm`: the clip of the L2 norm of all gradients of the
  // parameters together (> 0).
  ClippedAdam(std::vector<at::Tensor> parameters,
              const torch::optim::AdamOptions& options, double max_norm);

  // Scales every gradient by min(1, max_norm / (norm + 1e-6)), norm the L2
  // norm of all of them (clip_grad_norm_'s rule), and takes one Adam step.
  // Parameters without a gradient are skipped. Returns the norm before the
  // clip. Off the fused path (a GPU, non-float or strided tensors, weight
  // decay, amsgrad) it calls LibTorch's clip_grad_norm_ and Adam::step().
  double ClipAndStep();

  // Sets every gradient to undefined: the next backward pass then hands its
  // gradient buffers over instead of adding them into zeroed ones (one
  // pass less per parameter; the same values).
  void ClearGradients();

 private:
  bool FusedPathApplies() const;

  double max_norm_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_CLIPPED_ADAM_H_
