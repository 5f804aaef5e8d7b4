#include "ops/batchnorm_fold.h"

#include <cmath>
#include <string>

#include "ops/op_util.h"

namespace pagc::ops {

FoldedConv fold_batchnorm(const std::vector<float>& conv_weight, const std::vector<float>* conv_bias,
                          int64_t cout, const BatchNormStats& bn) {
  const std::string op = "batchnorm_fold";
  require(cout > 0, op, "Cout must be positive, got " + std::to_string(cout));
  require(!conv_weight.empty() && conv_weight.size() % static_cast<size_t>(cout) == 0, op,
          "conv weight of " + std::to_string(conv_weight.size()) + " floats is not a multiple of Cout " +
              std::to_string(cout));
  const size_t n = static_cast<size_t>(cout);
  auto check = [&](const std::vector<float>& v, const char* name) {
    require(v.size() == n, op, std::string("BatchNorm ") + name + " has " + std::to_string(v.size()) +
                                   " elements, expected Cout = " + std::to_string(cout));
  };
  check(bn.weight, "weight");
  check(bn.bias, "bias");
  check(bn.running_mean, "running_mean");
  check(bn.running_var, "running_var");
  const bool has_bias = conv_bias && !conv_bias->empty();
  if (has_bias)
    require(conv_bias->size() == n, op, "conv bias has " + std::to_string(conv_bias->size()) +
                                            " elements, expected Cout = " + std::to_string(cout));

  const size_t per_out = conv_weight.size() / n;
  FoldedConv f;
  f.weight.resize(conv_weight.size());
  f.bias.resize(n);
  for (size_t o = 0; o < n; ++o) {
    const double denom = static_cast<double>(bn.running_var[o]) + bn.eps;
    require(denom > 0 && std::isfinite(denom), op,
            "running_var + eps of channel " + std::to_string(o) + " is " + std::to_string(denom) +
                ", must be positive");
    const double s = bn.weight[o] / std::sqrt(denom);
    for (size_t i = 0; i < per_out; ++i)
      f.weight[o * per_out + i] = static_cast<float>(s * conv_weight[o * per_out + i]);
    const double b = has_bias ? (*conv_bias)[o] : 0.0;
    f.bias[o] = static_cast<float>(s * (b - bn.running_mean[o]) + bn.bias[o]);
  }
  return f;
}

}  // namespace pagc::ops
