#include "network/decoder_graph.h"

#include <cmath>

#include "base/error.h"
#include "ops/sinusoidal_table.h"

namespace pagc {
namespace {

using ops::Activation;
using Id = Graph::TensorId;

// EHC (docs/spec/PANOFORMER.md §3.2): per pool_i conv-BN-ReLU, width upsample ×2^i, conv-BN-ReLU, (h_i×1)
// depthwise collapse into a channel slice of one {1, W/4, Σc_i/4} map; then the 1×1 fuse with BN
// and ReLU. The positional table is added by the fuse GEMM as its residual (x = ReLU(..) + pos).
Id ehc(GraphBuilder& b, const ModelConfig& cfg, const std::string& p, const std::vector<Id>& pools, int H) {
  Graph& g = b.graph();
  const int64_t L = 2 * H / 4, D = cfg.layout_dim;
  int64_t total = 0;
  for (int i = 0; i < 4; ++i) total += cfg.stage_channels(i) * 2 / 4;
  const Id cat = g.add_tensor(p + ".decoder.concat", {1, L, total});
  int64_t offset = 0;
  for (int i = 0; i < 4; ++i) {
    const int64_t c = 2 * cfg.stage_channels(i), q = c / 4;
    const int64_t h = H / 4 >> i, w = L >> i, s = int64_t(1) << i;
    const std::string br = p + ".decoder.ghc_lst." + std::to_string(i);
    const Id a = g.add_tensor(br + ".a", {h, w, q});
    b.conv2d_bn(br + ".0.1", br + ".1", pools[i], a, {h, w, c, q, 3, 1, 1}, ConvOptions::circular(Activation::Relu));
    Id u = a;
    if (s > 1) {
      u = g.add_tensor(br + ".up", {h, L, q});
      b.pano_upsample_w(br + ".up", a, u, h, w, q, s);
    }
    const Id c2 = g.add_tensor(br + ".b", {h, L, q});
    b.conv2d_bn(br + ".4.1", br + ".5", u, c2, {h, L, q, q, 3, 1, 1}, ConvOptions::circular(Activation::Relu));
    b.height_collapse(br + ".7", c2, cat, h, L, q, total, offset);
    b.stage_slice(p + "_ehc_branch" + std::to_string(i), cat, offset, q);
    offset += q;
  }
  // pos: the file's table if present, else the sinusoidal one; stored (1, D, L) → token-major {L, D}.
  const std::string pos_name = p + ".horizon_refine.pos";
  // By value: the fuse GEMM's check computes it again when it runs.
  const GraphBuilder::HostFn pos_tokens = [h = &b.host(), pos_name, L, D] {
    std::vector<float> dl = h->has(pos_name) ? h->get(pos_name).data : ops::sinusoidal_table(D, L);
    std::vector<float> ld(static_cast<size_t>(L * D));
    for (int64_t d = 0; d < D; ++d)
      for (int64_t l = 0; l < L; ++l) ld[l * D + d] = dl[d * L + l];
    return ld;
  };
  const Tensor& pos = b.derived(p + ".pos_tokens", {L, D}, pos_tokens);
  if (b.keeping_stages()) {
    // `*_ehc` is the EHC output before the table is added, which the fused GEMM never stores:
    // compute it separately, only in this debug mode.
    const Id plain = g.add_tensor(p + ".ehc_plain", {L, D});
    b.linear_bn(p + ".decoder.fuse.0", p + ".decoder.fuse.1", cat, plain, L, total, D, Activation::Relu, nullptr);
    b.stage(p + "_ehc", plain);
  }
  const Id e = g.add_tensor(p + ".ehc", {L, D});
  b.linear_bn(p + ".decoder.fuse.0", p + ".decoder.fuse.1", cat, e, L, total, D, Activation::Relu, &pos, pos_tokens);
  return e;
}

// TransEn (pre-norm): x += MHA(LN1(x)); x += W2·ReLU(W1·LN2(x) + b1) + b2, per layer.
void transen(GraphBuilder& b, const ModelConfig& cfg, const std::string& p, Id x, int64_t L) {
  for (int l = 0; l < cfg.transen.layers; ++l)
    b.transen_layer(p + ".horizon_refine.transen.layers." + std::to_string(l), x, L, cfg.layout_dim,
                    cfg.transen.heads, cfg.transen.ffn);
}

}  // namespace

Id build_layout_decoder(GraphBuilder& b, const ModelConfig& cfg, const std::vector<Id>& pools, int H) {
  Graph& g = b.graph();
  const int64_t W = 2 * H, L = W / 4, D = cfg.layout_dim;
  const Id x = ehc(b, cfg, "layout", pools, H);
  transen(b, cfg, "layout", x, L);
  b.stage("layout_transen", x);
  const Id up = g.add_tensor("layout.up4", {1, W, D});
  b.pano_upsample_w("layout.emb_shared_latent.0", x, up, 1, L, D, 4);
  const Id lat = g.add_tensor("layout.latent", {1, W, kLayoutLatent});
  ConvOptions row = ConvOptions::circular(Activation::Relu);
  row.kernel_h = 1;  // a Conv1d along the width
  b.conv2d_bn("layout.emb_shared_latent.1.1", "layout.emb_shared_latent.2", up, lat, {1, W, D, kLayoutLatent, 3, 1, 1},
              row);
  b.stage("layout_upsample1d", lat);
  // pred_cor and pred_bon (Conv1d k1) as one GEMM: rows [corner, φ_c, φ_f].
  const Id out = g.add_tensor("layout", {W, 3});
  b.conv1x1_concat("layout.heads", {"layout.modalities.0.pred_cor", "layout.modalities.0.pred_bon"}, lat, out, W,
                   kLayoutLatent);
  g.keep(out);
  b.stage("layout", out);
  return out;
}

Id build_pose_decoder(GraphBuilder& b, const ModelConfig& cfg, const std::vector<Id>& pools, int H) {
  Graph& g = b.graph();
  const int64_t L = 2 * H / 4, D = cfg.layout_dim;
  const Id x = ehc(b, cfg, "pose", pools, H);
  transen(b, cfg, "pose", x, L);
  b.stage("pose_transen", x);
  const Id pooled = g.add_tensor("pose.pooled", {1, D});
  b.mean_rows("pose.mean", x, pooled, L, D);
  b.stage("pose_pooled", pooled);
  const Id hid = g.add_tensor("pose.hidden", {1, cfg.pose_hidden});
  b.linear("pose.head.0", pooled, hid, {1, D, cfg.pose_hidden}, {Activation::Relu});
  const Id out = g.add_tensor("pose", {1, 2});
  b.linear("pose.head.2", hid, out, {1, cfg.pose_hidden, 2});
  g.keep(out);
  return out;
}

}  // namespace pagc
