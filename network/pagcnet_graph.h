#pragma once
// Builds the whole PAGCNet of docs/spec/PAGCNET.md (backbone per docs/spec/PANOFORMER.md) for one input size as
// a Graph: every op a node, every activation a planned tensor, weights uploaded once (with
// BatchNorm folded, projections concatenated and layouts repacked at load).
#include <map>
#include <memory>
#include <string>

#include "engine/context.h"
#include "network/graph.h"
#include "network/model_config.h"
#include "network/weights/weight_store.h"

namespace pagc {

struct GraphOptions {
  // Keep every stage tensor alive (and separate where the fast path fuses it away) so it can be
  // read back: the golden tests and `pagc profile --stages` use this.
  bool keep_stages = false;
};

struct PagcnetGraph {
  Graph graph;
  int H = 0, W = 0;
  Graph::TensorId input = -1;   // {H, W, 3} normalised RGB
  Graph::TensorId depth = -1;   // {H, W, 1} D_p
  Graph::TensorId seg_bg = -1, seg_ir = -1;  // {H, W, 1} logits, -1 without the region decoder
  Graph::TensorId layout = -1;  // {W, 3}: [corner logit, φ_c, φ_f] per column
  Graph::TensorId pose = -1;    // {2}: ĥ_c, ĥ_u
  Graph::TensorId fhat = -1;    // decoderlayer_3 output {H/2, W/2, 2C}
  // Stage name -> tensor holding a snapshot of it (only with GraphOptions::keep_stages).
  std::map<std::string, Graph::TensorId> stages;
  uint64_t flops = 0;           // sum over all dispatches
};

// Throws Error(InvalidArgument) when H does not suit the config (validate_input_size).
std::unique_ptr<PagcnetGraph> build_pagcnet_graph(Context& ctx, const ModelConfig& config,
                                                  const HostWeights& host, DeviceWeights& device, int H,
                                                  const GraphOptions& options = {});

}  // namespace pagc
