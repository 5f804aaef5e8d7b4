#pragma once
// Folds an eval-mode BatchNorm (running statistics) into the convolution before it, at load:
//   BN(conv(x)) = s·(W∗x + b − mean) + β  with  s = γ / sqrt(var + eps)
//   ⇒ W' = s·W (per output channel),  b' = s·(b − mean) + β.
// Works for any weight whose leading dimension is the output channel (Conv1d/Conv2d
// [Cout, Cin/groups, k...], Linear [out, in]); not for ConvTranspose ([Cin, Cout, ...]).
#include <cstdint>
#include <vector>

namespace pagc::ops {

struct BatchNormStats {
  std::vector<float> weight, bias, running_mean, running_var;  // each [Cout]
  double eps = 1e-5;
};

struct FoldedConv {
  std::vector<float> weight;  // same layout as the conv weight given
  std::vector<float> bias;    // [Cout]; always present after folding
};

// conv_bias: nullptr or empty when the conv has no bias. Double math, rounded once to fp32.
// Throws pagc::Error on inconsistent sizes or a non-positive var + eps.
FoldedConv fold_batchnorm(const std::vector<float>& conv_weight, const std::vector<float>* conv_bias,
                          int64_t cout, const BatchNormStats& bn);

}  // namespace pagc::ops
