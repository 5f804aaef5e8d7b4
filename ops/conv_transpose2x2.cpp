#include "ops/conv_transpose2x2.h"

#include "ops/elementwise.h"

namespace pagc::ops {
namespace {
constexpr uint32_t kRows = 4 * 64;  // rows per workgroup: RM × local size in the shader
constexpr uint32_t kCols = 8;       // TN

ConvTranspose2x2::Params normalised(ConvTranspose2x2::Params p) {
  if (p.ldc == 0) p.ldc = p.Cout;
  return p;
}
}  // namespace

ConvTranspose2x2::ConvTranspose2x2(Context& ctx, const Params& params) : params_(normalised(params)) {
  const Params& p = params_;
  const std::string op = "conv_transpose2x2";
  require(p.H > 0 && p.W > 0 && p.Cin > 0 && p.Cout > 0, op,
          "H, W, Cin, Cout must be positive, got " + std::to_string(p.H) + "x" + std::to_string(p.W) + "x" +
              std::to_string(p.Cin) + " -> " + std::to_string(p.Cout));
  require(p.c_offset >= 0 && p.c_offset + p.Cout <= p.ldc, op,
          "output slice [" + std::to_string(p.c_offset) + ", +" + std::to_string(p.Cout) + ") exceeds ldc " +
              std::to_string(p.ldc));
  require(4 * p.H * p.W * p.ldc < (int64_t(1) << 32), op, "output exceeds 2^32 floats");
  PipelineDesc desc;
  desc.shader = "conv_transpose2x2";
  desc.bindings = {BindKind::Storage, BindKind::Storage, BindKind::Storage, BindKind::Storage};
  desc.push_size = 8;
  desc.constant(0, static_cast<uint32_t>(4 * p.Cout)).constant(1, p.Cin).constant(2, p.W).constant(3, p.ldc);
  desc.constant(4, p.Cout).constant(5, p.bias).constant(6, static_cast<uint32_t>(p.act));
  pipeline_ = &ctx.pipeline(desc);
}

void ConvTranspose2x2::record(Recording& rec, const Tensor& x, const Tensor& w_packed, const Tensor* bias,
                              const Tensor& out, const std::string& stage) const {
  const Params& p = params_;
  const std::string op = "conv_transpose2x2";
  require(x.numel() == p.H * p.W * p.Cin, op,
          "input " + x.shape_str() + " is not {" + std::to_string(p.H) + "," + std::to_string(p.W) + "," +
              std::to_string(p.Cin) + "}");
  require_size(x, p.H * p.W * p.Cin, op, "input");
  // The exact 2-D shape, so an unpacked [Cin,Cout,2,2] weight (same size) is caught.
  require(w_packed.shape == std::vector<int64_t>{4 * p.Cout, p.Cin}, op,
          "packed weight " + w_packed.shape_str() + " is not [" + std::to_string(4 * p.Cout) + "," +
              std::to_string(p.Cin) + "] (use pack_weight on the PyTorch [Cin,Cout,2,2] weight)");
  require_size(w_packed, 4 * p.Cout * p.Cin, op, "weight");
  require(!p.bias || (bias && bias->numel() == p.Cout), op, "bias must have Cout = " + std::to_string(p.Cout) + " elements");
  const int64_t out_floats = 4 * p.H * p.W * p.ldc;
  require(out.numel() >= out_floats, op,
          "output " + out.shape_str() + " is smaller than {" + std::to_string(2 * p.H) + "," +
              std::to_string(2 * p.W) + "," + std::to_string(p.ldc) + "}");
  require_size(out, out_floats, op, "output");

  const uint32_t M = static_cast<uint32_t>(p.H * p.W);
  struct {
    uint32_t M, c_off;
  } push{M, static_cast<uint32_t>(p.c_offset)};
  const BufferRange w_r = w_packed.range.sub(0, w_packed.bytes());
  Dispatch d;
  d.pipeline = pipeline_;
  d.bindings = {{x.range.sub(0, x.bytes()), Access::Read},
                {w_r, Access::Read},
                {p.bias ? bias->range.sub(0, bias->bytes()) : w_r, Access::Read},
                {out.range.sub(0, static_cast<VkDeviceSize>(out_floats) * 4), Access::Write}};
  d.groups[0] = div_up(M, kRows);
  d.groups[1] = div_up(4 * p.Cout, kCols);
  d.push_constants(push);
  d.op = op;
  d.stage = stage;
  d.flops = flops();
  d.bytes = 4ull * (M * p.Cin + 4 * p.Cout * p.Cin + 4ull * M * p.Cout);
  rec.dispatch(d);
}

std::vector<float> ConvTranspose2x2::pack_weight(const std::vector<float>& w, int64_t cin, int64_t cout) {
  require(cin > 0 && cout > 0, "conv_transpose2x2", "pack_weight: Cin and Cout must be positive");
  require(static_cast<int64_t>(w.size()) == cin * cout * 4, "conv_transpose2x2",
          "pack_weight: weight holds " + std::to_string(w.size()) + " floats, expected [" + std::to_string(cin) +
              "," + std::to_string(cout) + ",2,2]");
  std::vector<float> packed(w.size());
  for (int64_t ci = 0; ci < cin; ++ci)
    for (int64_t o = 0; o < cout; ++o)
      for (int64_t q = 0; q < 4; ++q) packed[(q * cout + o) * cin + ci] = w[(ci * cout + o) * 4 + q];
  return packed;
}

void ConvTranspose2x2::reference(const Params& params, const std::vector<float>& x, const std::vector<float>& w,
                                 const std::vector<float>* bias, std::vector<float>& out) {
  const Params p = normalised(params);
  const size_t need = static_cast<size_t>(4 * p.H * p.W * p.ldc);
  if (out.size() < need) out.resize(need, 0.0f);
  for (int64_t i = 0; i < p.H; ++i)
    for (int64_t j = 0; j < p.W; ++j) {
      const float* xp = &x[(i * p.W + j) * p.Cin];
      for (int64_t a = 0; a < 2; ++a)
        for (int64_t c = 0; c < 2; ++c)
          for (int64_t o = 0; o < p.Cout; ++o) {
            double s = p.bias ? (*bias)[o] : 0.0;
            for (int64_t ci = 0; ci < p.Cin; ++ci) s += double(xp[ci]) * w[((ci * p.Cout + o) * 2 + a) * 2 + c];
            const int64_t row = (2 * i + a) * (2 * p.W) + 2 * j + c;
            out[row * p.ldc + p.c_offset + o] = reference_activation(static_cast<float>(s), p.act);
          }
    }
}

}  // namespace pagc::ops
