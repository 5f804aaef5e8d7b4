#pragma once
// Elementwise maps over a flat tensor: act(a), act(a + b), act(a * b), act(alpha·a + beta).
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"
#include "ops/op_util.h"

namespace pagc::ops {

class Elementwise {
 public:
  enum class Kind : uint32_t { Unary = 0, Add = 1, Mul = 2, Affine = 3 };
  struct Params {
    Kind kind = Kind::Unary;
    Activation act = Activation::None;
    float alpha = 1.0f, beta = 0.0f;  // Affine only
  };

  Elementwise(Context& ctx, const Params& params);
  // `b` is ignored (may be empty) for Unary and Affine. `out` may alias `a` or `b`.
  void record(Recording& rec, const Tensor& a, const Tensor& b, const Tensor& out,
              const std::string& stage = "") const;

  static void reference(const Params& params, const std::vector<float>& a, const std::vector<float>& b,
                        std::vector<float>& out);

 private:
  Params params_;
  const Pipeline* pipeline_;
};

// CPU versions of the activations, matching shaders/activation.glsl.
float reference_activation(float v, Activation act);

}  // namespace pagc::ops
