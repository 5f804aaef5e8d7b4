#pragma once
// The shapes and options of the GraphBuilder's GEMM and convolution nodes, as named fields:
// the builder's calls take these instead of long runs of positional integers.
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/tensor.h"
#include "ops/op_util.h"
#include "network/graph.h"

namespace pagc {

// Where a node reads or writes in a token-major map whose rows are `ld` floats wide: its
// channels start at `offset` (a slice of a wider, e.g. concatenated, map). ld 0: the map is dense.
struct ChannelSlice {
  int64_t ld = 0;
  int64_t offset = 0;
};

// y {rows, Nout} = x {rows, K} · Wᵀ.
struct GemmShape {
  int64_t rows = 0, K = 0, Nout = 0;
};

// What follows the product and where it reads and writes: y = act(x·Wᵀ + b) + residual.
struct GemmOptions {
  ops::Activation act = ops::Activation::None;
  Graph::TensorId residual = -1;  // a graph tensor {rows, ≥ Nout} added at the end; −1: none
  ChannelSlice out, in;
};

// The tensors of a GEMM node that are not state-dict weights (derived at load), with host copies
// for its check: without `host_weight` the node is unchecked.
struct GemmTensors {
  const Tensor* weight = nullptr;    // [Nout, K]
  const Tensor* bias = nullptr;      // [Nout] or none
  const Tensor* residual = nullptr;  // a fixed [rows, Nout] tensor added at the end, or none
  std::function<std::vector<float>()> host_weight, host_bias, host_residual;
};

// A convolution on token-major maps {H, W, C}: kernel × kernel (or kernel_h × kernel), stride
// and zero padding the same on both axes.
struct ConvShape {
  int64_t H = 0, W = 0, Cin = 0, Cout = 0;
  int64_t kernel = 3, stride = 1, pad = 0;
};

struct ConvOptions {
  bool circular_w = false;  // W wraps around (the panorama's seam); H is zero-padded
  ops::Activation act = ops::Activation::None;
  int64_t kernel_h = 0;     // ≠ 0: a kernel_h × kernel kernel (1: no padding along H)
  int64_t groups = 1;
  ChannelSlice in, out;

  static ConvOptions circular(ops::Activation a) {
    ConvOptions o;
    o.circular_w = true;
    o.act = a;
    return o;
  }
};

}  // namespace pagc
