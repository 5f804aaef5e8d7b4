// Activations shared by every shader with a fused epilogue. ACT is a specialization constant:
// 0 none, 1 ReLU, 2 GELU (exact erf form, as nn.GELU), 3 sigmoid.

// erf with max abs error 1.2e-7 (Numerical Recipes erfc Chebyshev fit), in fp32.
float pagc_erf(float x) {
  float z = abs(x);
  float t = 1.0 / (1.0 + 0.5 * z);
  float r = t * exp(-z * z - 1.26551223 +
                    t * (1.00002368 + t * (0.37409196 + t * (0.09678418 + t * (-0.18628806 +
                    t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 +
                    t * (-0.82215223 + t * 0.17087277)))))))));
  return x >= 0.0 ? 1.0 - r : r - 1.0;
}

float pagc_act(float v, uint act) {
  if (act == 1u) return max(v, 0.0);
  if (act == 2u) return 0.5 * v * (1.0 + pagc_erf(v * 0.70710678118654752));
  if (act == 3u) return 1.0 / (1.0 + exp(-v));
  return v;
}
