// GraphBuilder: the 1-D / decoder nodes (width upsampling, TransEn, mean, BN-folded linears).
#include "engine/error.h"
#include "ops/batchnorm_fold.h"
#include "ops/pano_upsample_w.h"
#include "ops/reduce_mean.h"
#include "ops/transen_layer.h"
#include "pipeline/graph_builder.h"

namespace pagc {

void GraphBuilder::pano_upsample_w(const std::string& name, Id x, Id y, int64_t H, int64_t W, int64_t C, int64_t s) {
  ops::PanoUpsampleW::Params p;
  p.H = H;
  p.W = W;
  p.C = C;
  p.s = s;
  ops::PanoUpsampleW op(ctx_, p);
  Graph& g = graph_;
  node(name, {x, y}, [&g, op, x, y, name](Recording& rec) { op.record(rec, g.tensor(x), g.tensor(y), name); });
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
  Graph& g = graph_;
  node(prefix, {x, scratch}, [&g, op, w, x, scratch, prefix](Recording& rec) {
    op.record(rec, g.tensor(x), w, g.tensor(scratch), prefix);
  });
}

void GraphBuilder::mean_rows(const std::string& name, Id x, Id y, int64_t L, int64_t C) {
  ops::ReduceMean op(ctx_, {1, L, C});
  Graph& g = graph_;
  node(name, {x, y}, [&g, op, x, y, name](Recording& rec) { op.record(rec, g.tensor(x), g.tensor(y), name); });
}

void GraphBuilder::linear_bn(const std::string& prefix, const std::string& bn_prefix, Id x, Id y, int64_t rows,
                             int64_t K, int64_t Nout, ops::Activation act, const Tensor* residual) {
  // Works for Linear [N, K] and 1×1 convs [N, K, 1, 1] alike (leading dimension = outputs).
  auto fold = [&] {
    ops::BatchNormStats bn;
    bn.weight = host_.get(bn_prefix + ".weight").data;
    bn.bias = host_.get(bn_prefix + ".bias").data;
    bn.running_mean = host_.get(bn_prefix + ".running_mean").data;
    bn.running_var = host_.get(bn_prefix + ".running_var").data;
    const bool b = host_.has(prefix + ".bias");
    return ops::fold_batchnorm(host_.get(prefix + ".weight").data, b ? &host_.get(prefix + ".bias").data : nullptr,
                               Nout, bn);
  };
  const Tensor& w = derived(prefix + ".folded_weight", {Nout, K}, [&] { return fold().weight; });
  const Tensor& b = derived(prefix + ".folded_bias", {Nout}, [&] { return fold().bias; });
  gemm(prefix, w, &b, x, y, rows, K, Nout, act, -1, 0, 0, 0, 0, residual);
}

void GraphBuilder::conv1x1_concat(const std::string& name, const std::vector<std::string>& prefixes, Id x, Id y,
                                  int64_t rows, int64_t K) {
  int64_t n = 0;
  bool any_bias = false;
  for (const auto& p : prefixes) {
    n += host_.get(p + ".weight").shape[0];
    any_bias = any_bias || host_.has(p + ".bias");
  }
  const Tensor& w = derived(name + ".weight", {n, K}, [&] {
    std::vector<float> out;
    for (const auto& p : prefixes) {
      const auto& d = host_.get(p + ".weight").data;
      out.insert(out.end(), d.begin(), d.end());
    }
    return out;
  });
  const Tensor* b = nullptr;
  if (any_bias)
    b = &derived(name + ".bias", {n}, [&] {
      std::vector<float> out;
      for (const auto& p : prefixes) {
        const int64_t rows_p = host_.get(p + ".weight").shape[0];
        if (host_.has(p + ".bias")) {
          const auto& d = host_.get(p + ".bias").data;
          out.insert(out.end(), d.begin(), d.end());
        } else {
          out.insert(out.end(), static_cast<size_t>(rows_p), 0.0f);
        }
      }
      return out;
    });
  gemm(name, w, b, x, y, rows, K, n, ops::Activation::None);
}

}  // namespace pagc
