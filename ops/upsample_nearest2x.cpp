#include "ops/upsample_nearest2x.h"

namespace pagc::ops {
namespace {
const char* const kOp = "upsample_nearest2x";

UpsampleNearest2x::Params normalised(UpsampleNearest2x::Params p) {
  if (p.ldc == 0) p.ldc = p.C;
  return p;
}
}  // namespace

UpsampleNearest2x::UpsampleNearest2x(Context& ctx, const Params& params) : params_(normalised(params)) {
  const Params& p = params_;
  require(p.H > 0 && p.W > 0 && p.C > 0, kOp,
          "H, W, C must be positive, got {" + std::to_string(p.H) + "," + std::to_string(p.W) + "," +
              std::to_string(p.C) + "}");
  require(p.c_offset >= 0 && p.c_offset + p.C <= p.ldc, kOp,
          "output slice [" + std::to_string(p.c_offset) + ", +" + std::to_string(p.C) + ") exceeds ldc " +
              std::to_string(p.ldc));
  require(4 * p.H * p.W * p.ldc < (int64_t(1) << 32), kOp, "output exceeds 2^32 floats");
  vec4_ = p.C % 4 == 0 && p.ldc % 4 == 0 && p.c_offset % 4 == 0;
  PipelineDesc desc;
  desc.shader = ShaderId::upsample_nearest2x;
  desc.bindings = {BindKind::Storage, BindKind::Storage};
  desc.push_size = 8;
  desc.constant(0, p.C).constant(1, p.W).constant(2, p.ldc).constant(3, vec4_);
  pipeline_ = &ctx.pipeline(desc);
}

void UpsampleNearest2x::record(Recording& rec, const Tensor& x, const Tensor& out, const std::string& stage) const {
  const Params& p = params_;
  const int64_t n = p.H * p.W * p.C;
  require(x.numel() == n, kOp,
          "input " + x.shape_str() + " is not {" + std::to_string(p.H) + "," + std::to_string(p.W) + "," +
              std::to_string(p.C) + "}");
  require_size(x, n, kOp, "input");
  const int64_t out_floats = 4 * p.H * p.W * p.ldc;
  require(out.numel() >= out_floats, kOp,
          "output " + out.shape_str() + " is smaller than {" + std::to_string(2 * p.H) + "," +
              std::to_string(2 * p.W) + "," + std::to_string(p.ldc) + "}");
  require_size(out, out_floats, kOp, "output");
  const uint32_t groups = static_cast<uint32_t>(vec4_ ? n / 4 : n);
  struct {
    uint32_t groups, c_off;
  } push{groups, static_cast<uint32_t>(p.c_offset)};
  Dispatch d;
  d.pipeline = pipeline_;
  d.bindings = {{x.range.sub(0, x.bytes()), Access::Read},
                {out.range.sub(0, static_cast<VkDeviceSize>(out_floats) * 4), Access::Write}};
  set_groups_1d(d, div_up(groups, 64));
  d.push_constants(push);
  d.op = kOp;
  d.stage = stage;
  d.flops = 0;
  d.bytes = 4ull * 5 * n;  // one read, four writes per value
  rec.dispatch(d);
}

void UpsampleNearest2x::reference(const Params& params, const std::vector<float>& x, std::vector<float>& out) {
  const Params p = normalised(params);
  const size_t need = static_cast<size_t>(4 * p.H * p.W * p.ldc);
  if (out.size() < need) out.resize(need, 0.0f);
  for (int64_t y = 0; y < 2 * p.H; ++y)
    for (int64_t xo = 0; xo < 2 * p.W; ++xo)
      for (int64_t c = 0; c < p.C; ++c)
        out[(y * 2 * p.W + xo) * p.ldc + p.c_offset + c] = x[((y / 2) * p.W + xo / 2) * p.C + c];
}

}  // namespace pagc::ops
