#pragma once
// The layout and pose decoders of docs/spec/PAGCNET.md on top of the backbone's pool_0..3: HoHoNet's
// EHC height compression, sinusoidal position table, TransEn, and for layout Upsample1D and the
// boundary/corner heads; for pose the mean over positions and a two-layer MLP.
#include <vector>

#include "network/graph_builder.h"
#include "network/model_config.h"

namespace pagc {

// Returns the {W, 3} tensor [corner logit, φ_c, φ_f] per column.
Graph::TensorId build_layout_decoder(GraphBuilder& b, const ModelConfig& cfg,
                                     const std::vector<Graph::TensorId>& pools, int H);
// Returns the {2} tensor [ĥ_c, ĥ_u].
Graph::TensorId build_pose_decoder(GraphBuilder& b, const ModelConfig& cfg,
                                   const std::vector<Graph::TensorId>& pools, int H);

}  // namespace pagc
