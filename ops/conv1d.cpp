#include "ops/conv1d.h"

namespace pagc::ops {
namespace {
const char* const kOp = "conv1d";

int64_t round_up(int64_t v, int64_t a) { return (v + a - 1) / a * a; }

Conv1d::Params normalised(Conv1d::Params p) {
  if (p.ldc == 0) p.ldc = p.Cout;
  return p;
}

Conv1d::Params validated(const Conv1d::Params& params) {
  const Conv1d::Params p = normalised(params);
  require(p.L > 0 && p.Cin > 0 && p.Cout > 0, kOp,
          "L, Cin, Cout must be positive, got L=" + std::to_string(p.L) + " Cin=" + std::to_string(p.Cin) +
              " Cout=" + std::to_string(p.Cout));
  require(p.k == 1 || p.k == 3, kOp, "kernel size must be 1 or 3, got " + std::to_string(p.k));
  require(p.c_offset >= 0 && p.c_offset + p.Cout <= p.ldc, kOp,
          "output slice [" + std::to_string(p.c_offset) + ", +" + std::to_string(p.Cout) + ") exceeds ldc " +
              std::to_string(p.ldc));
  require(p.k == 1 || p.act == Activation::None || p.ldc == p.Cout, kOp,
          "k = 3 with an activation needs a dense output (ldc = Cout): the activation is a pass over whole rows");
  return p;
}
}  // namespace

Conv1d::Conv1d(Context& ctx, const Params& params) : params_(validated(params)) {
  const Params& p = params_;
  const int64_t align = static_cast<int64_t>(ctx.binding_alignment() / 4);
  ld_ = round_up(p.Cin, align);
  tap_stride_ = p.k == 1 ? p.Cout * p.Cin : round_up(p.Cout * p.Cin, align);
  Gemm::Params g;
  g.M = p.L;
  g.N = p.Cout;
  g.K = p.Cin;
  g.lda = p.input_halo || p.k == 3 ? ld_ : p.Cin;
  g.ldc = p.ldc;
  g.c_offset = p.c_offset;
  if (p.k == 1) {
    g.bias = p.bias;
    g.act = p.act;
    taps_.emplace_back(ctx, g);
    return;
  }
  g.bias = p.bias;
  taps_.emplace_back(ctx, g);
  g.bias = false;
  g.residual = true;
  g.ldr = p.ldc;
  g.r_offset = p.c_offset;
  taps_.emplace_back(ctx, g);
  taps_.emplace_back(ctx, g);
  if (!p.input_halo) pad_.emplace_back(ctx, PanoUpsampleW::Params{1, p.L, p.Cin, 1, 1, ld_, 0});
  if (p.act != Activation::None) act_.emplace_back(ctx, Elementwise::Params{Elementwise::Kind::Unary, p.act});
}

void Conv1d::record(Recording& rec, const Tensor& x, const Tensor& w_packed, const Tensor* bias, const Tensor* scratch,
                    const Tensor& out, const std::string& stage) const {
  const Params& p = params_;
  if (p.input_halo) {
    require(x.numel() >= padded_floats(), kOp,
            "padded input " + x.shape_str() + " is smaller than {" + std::to_string(p.L + 2) + "," +
                std::to_string(ld_) + "} (input_halo: rows 0 and L+1 hold the circular halo)");
    require_size(x, padded_floats(), kOp, "input");
  } else {
    require(x.numel() == p.L * p.Cin, kOp,
            "input " + x.shape_str() + " is not {" + std::to_string(p.L) + "," + std::to_string(p.Cin) + "}");
    require_size(x, p.L * p.Cin, kOp, "input");
  }
  require(w_packed.numel() == packed_weight_floats(), kOp,
          "packed weight " + w_packed.shape_str() + " holds " + std::to_string(w_packed.numel()) + " floats, expected " +
              std::to_string(packed_weight_floats()) + " (use pack_weight on the PyTorch [" + std::to_string(p.Cout) +
              "," + std::to_string(p.Cin) + "," + std::to_string(p.k) + "] weight)");
  require(!p.bias || (bias && bias->numel() == p.Cout), kOp,
          "bias must have Cout = " + std::to_string(p.Cout) + " elements");
  require(out.numel() >= p.L * p.ldc, kOp,
          "output " + out.shape_str() + " is smaller than {" + std::to_string(p.L) + "," + std::to_string(p.ldc) + "}");
  require_size(out, p.L * p.ldc, kOp, "output");
  const bool own_pad = p.k == 3 && !p.input_halo;
  if (own_pad) {
    require(scratch != nullptr, kOp, "k = 3 without input_halo needs a scratch tensor for the padded input");
    require_size(*scratch, padded_floats(), kOp, "scratch");
  }

  const std::string st = stage.empty() ? std::string(kOp) : stage;
  const Tensor c{out.range.sub(0, static_cast<VkDeviceSize>(p.L * p.ldc) * 4), {p.L, p.ldc}};
  auto tap_weight = [&](int64_t t) {
    return Tensor{w_packed.range.sub(static_cast<VkDeviceSize>(t * tap_stride_) * 4,
                                     static_cast<VkDeviceSize>(p.Cout * p.Cin) * 4),
                  {p.Cout, p.Cin}};
  };
  // Rows r.. of the padded layout, as long as a Gemm over L rows with lda = ld reads.
  auto rows_from = [&](const Tensor& padded, int64_t r) {
    return Tensor{padded.range.sub(static_cast<VkDeviceSize>(r * ld_) * 4,
                                   static_cast<VkDeviceSize>((p.L - 1) * ld_ + p.Cin) * 4),
                  {p.L, ld_}};
  };
  if (p.k == 1) {
    const Tensor a = p.input_halo ? rows_from(x, 1) : x;
    taps_[0].record(rec, a, tap_weight(0), bias, nullptr, c, st);
    return;
  }
  Tensor padded = x;
  if (own_pad) {
    padded = Tensor{scratch->range.sub(0, static_cast<VkDeviceSize>(padded_floats()) * 4), {p.L + 2, ld_}};
    pad_[0].record(rec, x, padded, st + ".pad");
  }
  taps_[0].record(rec, rows_from(padded, 0), tap_weight(0), bias, nullptr, c, st + ".tap0");
  taps_[1].record(rec, rows_from(padded, 1), tap_weight(1), nullptr, &c, c, st + ".tap1");
  taps_[2].record(rec, rows_from(padded, 2), tap_weight(2), nullptr, &c, c, st + ".tap2");
  if (!act_.empty()) act_[0].record(rec, c, c, c, st + ".act");
}

std::vector<float> Conv1d::pack_weight(const std::vector<float>& w) const {
  const Params& p = params_;
  require(static_cast<int64_t>(w.size()) == p.Cout * p.Cin * p.k, kOp,
          "pack_weight: weight holds " + std::to_string(w.size()) + " floats, expected [" + std::to_string(p.Cout) +
              "," + std::to_string(p.Cin) + "," + std::to_string(p.k) + "]");
  std::vector<float> packed(static_cast<size_t>(packed_weight_floats()), 0.0f);
  for (int64_t t = 0; t < p.k; ++t)
    for (int64_t o = 0; o < p.Cout; ++o)
      for (int64_t ci = 0; ci < p.Cin; ++ci) packed[t * tap_stride_ + o * p.Cin + ci] = w[(o * p.Cin + ci) * p.k + t];
  return packed;
}

void Conv1d::reference(const Params& params, const std::vector<float>& x, const std::vector<float>& w,
                       const std::vector<float>* bias, std::vector<float>& out) {
  const Params p = normalised(params);
  if (out.size() < static_cast<size_t>(p.L * p.ldc)) out.resize(static_cast<size_t>(p.L * p.ldc), 0.0f);
  const int64_t half = p.k / 2;
  for (int64_t l = 0; l < p.L; ++l)
    for (int64_t o = 0; o < p.Cout; ++o) {
      double s = p.bias ? (*bias)[o] : 0.0;
      for (int64_t t = 0; t < p.k; ++t) {
        const int64_t src = ((l + t - half) % p.L + p.L) % p.L;
        for (int64_t ci = 0; ci < p.Cin; ++ci) s += double(x[src * p.Cin + ci]) * w[(o * p.Cin + ci) * p.k + t];
      }
      out[l * p.ldc + p.c_offset + o] = reference_activation(static_cast<float>(s), p.act);
    }
}

}  // namespace pagc::ops
