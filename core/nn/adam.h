#ifndef MIRAGE_CORE_NN_ADAM_H_
#define MIRAGE_CORE_NN_ADAM_H_

#include <vector>

#include "core/nn/backprop.h"
#include "core/nn/mlp.h"

namespace mirage::nn {

// Adam (Kingma & Ba) with bias correction, as torch.optim.Adam without weight decay.
class Adam {
 public:
  explicit Adam(const Mlp& mlp, double beta1 = 0.9, double beta2 = 0.999, double epsilon = 1e-8);

  // One update of every parameter of 'mlp' from 'grads' with learning rate 'lr'.
  void Step(const MlpGradients& grads, double lr, Mlp* mlp);
  int steps() const { return steps_; }

 private:
  double beta1_, beta2_, epsilon_;
  int steps_ = 0;
  MlpGradients m_, v_;
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_ADAM_H_
