// GraphBuilder: the 1-D / decoder nodes (width upsampling, TransEn, mean, BN-folded linears).
#include "base/error.h"
#include "ops/batchnorm_fold.h"
#include "ops/pano_upsample_w.h"
#include "ops/reduce_mean.h"
#include "ops/transen_layer.h"
#include "network/graph_builder.h"

namespace pagc {

void GraphBuilder::pano_upsample_w(const std::string& name, Id x, Id y, int64_t H, int64_t W, int64_t C, int64_t s) {
  ops::PanoUpsampleW::Params p;
  p.H = H;
  p.W = W;
  p.C = C;
  p.s = s;
  ops::PanoUpsampleW op(ctx_, p);
  Graph& g = graph_;
  add_op(name, "pano_upsample_w", {{x}, {{y}}},
         [&g, op, x, y, name](Recording& rec) { op.record(rec, g.tensor(x), g.tensor(y), name); },
         [p](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
           ops::PanoUpsampleW::reference(p, in[0], out[0]);
         });
}

void GraphBuilder::transen_layer(const std::string& prefix, Id x, int64_t L, int64_t d, int64_t heads, int64_t ffn) {
  ops::TransEnLayer::Params p;
  p.L = L;
  p.d = d;
  p.heads = heads;
  p.ffn = ffn;
  ops::TransEnLayer op(ctx_, p);
  flops_ += 2ull * L * d * (4 * d + 2 * ffn) + 4ull * L * L * d;
  ops::TransEnLayer::Weights w;
  w.norm1_weight = weight(prefix + ".norm1.weight");
  w.norm1_bias = weight(prefix + ".norm1.bias");
  w.norm2_weight = weight(prefix + ".norm2.weight");
  w.norm2_bias = weight(prefix + ".norm2.bias");
  w.linear1_weight = weight(prefix + ".linear1.weight");
  w.linear1_bias = weight(prefix + ".linear1.bias");
  w.linear2_weight = weight(prefix + ".linear2.weight");
  w.linear2_bias = weight(prefix + ".linear2.bias");
  const auto& attn = op.attention();
  w.attn.in_proj = derived(prefix + ".self_attn.in_proj.packed",
                           {static_cast<int64_t>(attn.pack_in_proj(host_.get(prefix + ".self_attn.in_proj_weight").data,
                                                                   host_.get(prefix + ".self_attn.in_proj_bias").data)
                                                     .size())},
                           [&] {
                             return attn.pack_in_proj(host_.get(prefix + ".self_attn.in_proj_weight").data,
                                                      host_.get(prefix + ".self_attn.in_proj_bias").data);
                           });
  w.attn.out_proj_weight = weight(prefix + ".self_attn.out_proj.weight");
  w.attn.out_proj_bias = weight(prefix + ".self_attn.out_proj.bias");
  const Id scratch = graph_.add_tensor(prefix + ".scratch", {op.scratch_floats()});
  // The check runs the whole layer's reference (in place on x) on the PyTorch-layout weights.
  auto expected = [p, h = &host_, prefix](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    auto get = [&](const std::string& n) { return h->get(prefix + n).data; };
    ops::TransEnLayer::HostWeights hw;
    hw.norm1_weight = get(".norm1.weight");
    hw.norm1_bias = get(".norm1.bias");
    hw.in_proj_weight = get(".self_attn.in_proj_weight");
    hw.in_proj_bias = get(".self_attn.in_proj_bias");
    hw.out_proj_weight = get(".self_attn.out_proj.weight");
    hw.out_proj_bias = get(".self_attn.out_proj.bias");
    hw.norm2_weight = get(".norm2.weight");
    hw.norm2_bias = get(".norm2.bias");
    hw.linear1_weight = get(".linear1.weight");
    hw.linear1_bias = get(".linear1.bias");
    hw.linear2_weight = get(".linear2.weight");
    hw.linear2_bias = get(".linear2.bias");
    out[0] = in[0];
    ops::TransEnLayer::reference(p, out[0], hw);
  };
  Graph& g = graph_;
  add_op(prefix, "transen_layer", {{x}, {{x}}, {scratch}}, [&g, op, w, x, scratch, prefix](Recording& rec) {
    op.record(rec, g.tensor(x), w, g.tensor(scratch), prefix);
  }, std::move(expected));
}

void GraphBuilder::mean_rows(const std::string& name, Id x, Id y, int64_t L, int64_t C) {
  ops::ReduceMean op(ctx_, {1, L, C});
  Graph& g = graph_;
  add_op(name, "reduce_mean", {{x}, {{y}}},
         [&g, op, x, y, name](Recording& rec) { op.record(rec, g.tensor(x), g.tensor(y), name); },
         [p = op.params()](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
           ops::ReduceMean::reference(p, in[0], out[0]);
         });
}

void GraphBuilder::linear_bn(const std::string& prefix, const std::string& bn_prefix, Id x, Id y, int64_t rows,
                             int64_t K, int64_t Nout, ops::Activation act, const Tensor* residual,
                             HostFn residual_host) {
  // Works for Linear [N, K] and 1×1 convs [N, K, 1, 1] alike (leading dimension = outputs).
  // By value: the check calls it again when it runs.
  auto fold = [h = &host_, prefix, bn_prefix, Nout] {
    ops::BatchNormStats bn;
    bn.weight = h->get(bn_prefix + ".weight").data;
    bn.bias = h->get(bn_prefix + ".bias").data;
    bn.running_mean = h->get(bn_prefix + ".running_mean").data;
    bn.running_var = h->get(bn_prefix + ".running_var").data;
    const bool b = h->has(prefix + ".bias");
    return ops::fold_batchnorm(h->get(prefix + ".weight").data, b ? &h->get(prefix + ".bias").data : nullptr, Nout,
                               bn);
  };
  const Tensor& w = derived(prefix + ".folded_weight", {Nout, K}, [&] { return fold().weight; });
  const Tensor& b = derived(prefix + ".folded_bias", {Nout}, [&] { return fold().bias; });
  GemmTensors t;
  t.weight = &w;
  t.bias = &b;
  t.residual = residual;
  t.host_weight = [fold] { return fold().weight; };
  t.host_bias = [fold] { return fold().bias; };
  t.host_residual = std::move(residual_host);
  GemmOptions o;
  o.act = act;
  gemm(prefix, x, y, {rows, K, Nout}, t, o);
}

void GraphBuilder::conv1x1_concat(const std::string& name, const std::vector<std::string>& prefixes, Id x, Id y,
                                  int64_t rows, int64_t K) {
  int64_t n = 0;
  bool any_bias = false;
  for (const auto& p : prefixes) {
    n += host_.get(p + ".weight").shape[0];
    any_bias = any_bias || host_.has(p + ".bias");
  }
  // By value: the check calls them again when it runs.
  auto host_w = [h = &host_, prefixes] {
    std::vector<float> out;
    for (const auto& p : prefixes) {
      const auto& d = h->get(p + ".weight").data;
      out.insert(out.end(), d.begin(), d.end());
    }
    return out;
  };
  auto host_b = [h = &host_, prefixes] {
    std::vector<float> out;
    for (const auto& p : prefixes) {
      const int64_t rows_p = h->get(p + ".weight").shape[0];
      if (h->has(p + ".bias")) {
        const auto& d = h->get(p + ".bias").data;
        out.insert(out.end(), d.begin(), d.end());
      } else {
        out.insert(out.end(), static_cast<size_t>(rows_p), 0.0f);
      }
    }
    return out;
  };
  const Tensor& w = derived(name + ".weight", {n, K}, host_w);
  const Tensor* b = nullptr;
  if (any_bias) b = &derived(name + ".bias", {n}, host_b);
  GemmTensors t;
  t.weight = &w;
  t.bias = b;
  t.host_weight = host_w;
  if (any_bias) t.host_bias = host_b;
  gemm(name, x, y, {rows, K, n}, t);
}

}  // namespace pagc
