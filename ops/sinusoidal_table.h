#pragma once
// HoHoNet TransEn's fixed positional table (lib/model/horizon_refinement/attention.py), for any
// sequence length L and even width d: channel 2i = sin(p·e^(2i·(−ln 10000/d))), channel 2i+1 =
// cos(the same angle), i.e. both channels of a pair share the frequency 10000^(−2i/d). Computed
// in double and rounded once. PyTorch builds its `pos` buffer in fp32 (argument rounded to fp32),
// so the two differ by up to ~|p|·6e-8 (≤ 2e-5 at L = 256); a checkpoint that stores `pos` should
// use the stored table. Host-side: the table is a constant uploaded with the weights and added
// to the sequence with an Elementwise Add.
#include <cstdint>
#include <vector>

namespace pagc::ops {

// HoHoNet's layout (d, L): t[c·L + p] (the `pos` buffer without its batch axis).
std::vector<float> sinusoidal_table(int64_t d, int64_t L);
// Token-major {L, d}: t[p·d + c], the layout of the sequence it is added to.
std::vector<float> sinusoidal_table_tokens(int64_t L, int64_t d);

}  // namespace pagc::ops
