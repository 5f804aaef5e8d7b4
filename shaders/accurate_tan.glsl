// tan(a) for |a| < π/2 to about 3 ulp (relative), independent of the driver's built-in tan
// (Vulkan only bounds it through sin/cos: 2^-11 absolute, far too loose near 0 and π/2).
// |a| ≤ π/4: Cephes' tanf minimax x + x³·P(x²) (peak relative error 3.3e-7).
// |a| > π/4: tan a = 1/tan(π/2 − |a|), with π/2 split in two floats; π/2_hi − |a| is exact
// (Sterbenz: |a| ∈ [π/4, π/2]) and the low part is added after. `precise` stops the compiler
// from re-associating the two constant additions, which would drop the low part.
float accurate_tan(float a) {
  const float PIO2_HI = 1.57079637050628662109375;   // float(π/2), above π/2 by 4.37e-8
  const float PIO2_LO = -4.37113900018624283e-8;     // π/2 − PIO2_HI
  const float PIO4 = 0.785398185253143310546875;     // PIO2_HI / 2 exactly
  const float x0 = abs(a);
  const bool reflect = x0 > PIO4;
  precise float r = (PIO2_HI - x0) + PIO2_LO;
  const float x = reflect ? r : x0;
  const float z = x * x;
  float p = 9.38540185543e-3;
  p = p * z + 3.11992232697e-3;
  p = p * z + 2.44301354525e-2;
  p = p * z + 5.34112807005e-2;
  p = p * z + 1.33387994085e-1;
  p = p * z + 3.33331568548e-1;
  const float t = x + x * z * p;
  const float v = reflect ? 1.0 / t : t;
  return a < 0.0 ? -v : v;
}
