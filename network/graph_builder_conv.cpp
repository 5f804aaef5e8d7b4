// GraphBuilder: the convolution nodes (Conv2d, BN-folded Conv2d, transposed conv).
#include "base/error.h"
#include "ops/batchnorm_fold.h"
#include "ops/conv2d.h"
#include "ops/conv_transpose2x2.h"
#include "network/graph_builder.h"

namespace pagc {
namespace {

struct ConvSpec {
  int64_t H, W, Cin, Cout, kh, kw, stride, ph, pw;
  bool circular_w;
  ops::Activation act;
  int64_t groups = 1, upsample = 1, ldi = 0, in_offset = 0, ldc = 0, c_offset = 0;
};

ops::Conv2d::Params conv_params(const ConvSpec& s, bool bias) {
  ops::Conv2d::Params p;
  p.H = s.H;
  p.W = s.W;
  p.Cin = s.Cin;
  p.Cout = s.Cout;
  p.kh = s.kh;
  p.kw = s.kw;
  p.sh = p.sw = s.stride;
  p.ph = s.ph;
  p.pw = s.pw;
  p.pad_h = ops::Padding::Zero;
  p.pad_w = s.circular_w ? ops::Padding::Circular : ops::Padding::Zero;
  p.groups = s.groups;
  p.upsample = s.upsample;
  p.bias = bias;
  p.act = s.act;
  p.ldi = s.ldi;
  p.in_offset = s.in_offset;
  p.ldc = s.ldc;
  p.c_offset = s.c_offset;
  return p;
}

// The eval BatchNorm under `prefix` from the host weights.
ops::BatchNormStats batchnorm_stats(const HostWeights& host, const std::string& prefix) {
  ops::BatchNormStats bn;
  bn.weight = host.get(prefix + ".weight").data;
  bn.bias = host.get(prefix + ".bias").data;
  bn.running_mean = host.get(prefix + ".running_mean").data;
  bn.running_var = host.get(prefix + ".running_var").data;
  return bn;
}

}  // namespace

// Shared by every conv node: packs (and optionally BN-folds) the weights once, adds the node.
static void add_conv_node(GraphBuilder& b, const std::string& name, const std::string& prefix,
                          const std::string& bn_prefix, GraphBuilder::Id x, GraphBuilder::Id y, const ConvSpec& s) {
  const HostWeights& host = b.host();
  const auto& w = host.get(prefix + ".weight");
  const bool conv_bias = host.has(prefix + ".bias");
  const bool has_bias = conv_bias || !bn_prefix.empty();
  ops::Conv2d op(b.context(), conv_params(s, has_bias));
  if (w.data.size() != static_cast<size_t>(s.Cout * (s.Cin / s.groups) * s.kh * s.kw))
    throw Error(ErrorKind::Internal, prefix + ".weight " + shape_str(w.shape) + " does not fit the graph's conv");
  b.add_flops(op.flops());
  const std::string packed_name = name + ".packed";
  const Tensor& pw = b.derived(packed_name, op.packed_weight_shape(), [&] {
    if (bn_prefix.empty()) return op.pack_weights(w.data);
    auto folded = ops::fold_batchnorm(w.data, conv_bias ? &host.get(prefix + ".bias").data : nullptr, s.Cout,
                                      batchnorm_stats(host, bn_prefix));
    return op.pack_weights(folded.weight);
  });
  Tensor bias{};
  if (has_bias) {
    bias = b.derived(name + ".bias_final", {s.Cout}, [&] {
      if (bn_prefix.empty()) return host.get(prefix + ".bias").data;
      return ops::fold_batchnorm(w.data, conv_bias ? &host.get(prefix + ".bias").data : nullptr, s.Cout,
                                 batchnorm_stats(host, bn_prefix))
          .bias;
    });
  }
  const Tensor packed = pw;
  // The check: Conv2d::reference on the PyTorch-layout weight (folded again on the host), so the
  // packing and the fold on the device side are verified too.
  auto expected = [p = op.params(), h = &host, prefix, bn_prefix, conv_bias, Cout = s.Cout](
                      const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    const std::vector<float>& w = h->get(prefix + ".weight").data;
    const std::vector<float>* cb = conv_bias ? &h->get(prefix + ".bias").data : nullptr;
    if (bn_prefix.empty()) {
      ops::Conv2d::reference(p, in[0], w, cb, out[0]);
    } else {
      const ops::FoldedConv f = ops::fold_batchnorm(w, cb, Cout, batchnorm_stats(*h, bn_prefix));
      ops::Conv2d::reference(p, in[0], f.weight, &f.bias, out[0]);
    }
  };
  const NodeIo io{{x}, {{y, s.ldc ? s.ldc : s.Cout, s.c_offset, s.Cout, op.out_h() * op.out_w()}}};
  Graph& g = b.graph();
  b.add_op(name, s.groups > 1 ? "conv2d_depthwise" : "conv2d", io,
           [&g, op, packed, bias, has_bias, x, y, name](Recording& rec) {
             op.record(rec, g.tensor(x), packed, has_bias ? &bias : nullptr, g.tensor(y), name);
           },
           std::move(expected));
}

namespace {

ConvSpec spec_of(const ConvShape& s, const ConvOptions& o) {
  const int64_t kh = o.kernel_h ? o.kernel_h : s.kernel;
  ConvSpec c{s.H, s.W, s.Cin, s.Cout, kh, s.kernel, s.stride, o.kernel_h == 1 ? 0 : s.pad, s.pad, o.circular_w, o.act};
  c.groups = o.groups;
  c.ldi = o.in.ld;
  c.in_offset = o.in.offset;
  c.ldc = o.out.ld;
  c.c_offset = o.out.offset;
  return c;
}

}  // namespace

void GraphBuilder::conv2d(const std::string& prefix, Id x, Id y, const ConvShape& shape, const ConvOptions& options) {
  add_conv_node(*this, prefix, prefix, "", x, y, spec_of(shape, options));
}

void GraphBuilder::conv2d_bn(const std::string& prefix, const std::string& bn_prefix, Id x, Id y,
                             const ConvShape& shape, const ConvOptions& options) {
  add_conv_node(*this, prefix, prefix, bn_prefix, x, y, spec_of(shape, options));
}

void GraphBuilder::conv2d_upsampled(const std::string& prefix, Id x, Id y, int64_t H, int64_t W, int64_t Cin,
                                    int64_t Cout, int64_t upsample, ops::Activation act, const std::string& bn_prefix) {
  ConvSpec s{H, W, Cin, Cout, 3, 3, 1, 1, 1, false, act};
  s.upsample = upsample;
  add_conv_node(*this, prefix, prefix, bn_prefix, x, y, s);
}

void GraphBuilder::height_collapse(const std::string& prefix, Id x, Id y, int64_t H, int64_t W, int64_t C,
                                   int64_t out_ldc, int64_t out_offset) {
  ConvSpec s{H, W, C, C, H, 1, 1, 0, 0, false, ops::Activation::None};
  s.groups = C;
  s.ldc = out_ldc;
  s.c_offset = out_offset;
  add_conv_node(*this, prefix, prefix, "", x, y, s);
}

void GraphBuilder::conv_transpose(const std::string& prefix, Id x, Id y, int64_t H, int64_t W, int64_t Cin,
                                  int64_t Cout, int64_t ldc, int64_t c_offset) {
  ops::ConvTranspose2x2::Params p;
  p.H = H;
  p.W = W;
  p.Cin = Cin;
  p.Cout = Cout;
  p.ldc = ldc;
  p.c_offset = c_offset;
  p.bias = host_.has(prefix + ".bias");
  ops::ConvTranspose2x2 op(ctx_, p);
  flops_ += op.flops();
  const Tensor w = derived(prefix + ".packed", {4 * Cout, Cin}, [&] {
    return ops::ConvTranspose2x2::pack_weight(host_.get(prefix + ".weight").data, Cin, Cout);
  });
  const Tensor bias = p.bias ? weight(prefix + ".bias") : Tensor{};
  const Id scratch = graph_.add_tensor(prefix + ".scratch", {op.scratch_floats()});
  const NodeIo io{{x}, {{y, ldc ? ldc : Cout, c_offset, Cout, 4 * H * W}}, {scratch}};
  // The check: against the PyTorch [Cin, Cout, 2, 2] weight, so pack_weight is verified too.
  Graph& g = graph_;
  add_op(prefix, "conv_transpose2x2", io, [&g, op, w, bias, x, scratch, y, prefix](Recording& rec) {
    op.record(rec, g.tensor(x), w, bias.range.valid() ? &bias : nullptr, g.tensor(scratch), g.tensor(y), prefix);
  }, [p, hw = host_fn(prefix + ".weight"), hb = p.bias ? host_fn(prefix + ".bias") : HostFn{}](
         const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    const std::vector<float> b = hb ? hb() : std::vector<float>{};
    ops::ConvTranspose2x2::reference(p, in[0], hw(), p.bias ? &b : nullptr, out[0]);
  });
}

}  // namespace pagc
