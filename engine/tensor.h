#pragma once
// A view of fp32 data in device memory with a shape. Activations are token-major: a feature map
// of H×W pixels and C channels is shape {H, W, C}, row-major, C fastest.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/buffer.h"

namespace pagc {

struct Tensor {
  BufferRange range;
  std::vector<int64_t> shape;

  int64_t numel() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return shape.empty() ? 0 : n;
  }
  size_t bytes() const { return static_cast<size_t>(numel()) * sizeof(float); }
  int64_t dim(int i) const { return shape.at(i < 0 ? shape.size() + i : i); }
  int rank() const { return static_cast<int>(shape.size()); }
  std::string shape_str() const;
  // The same memory with another shape of equal size.
  Tensor reshaped(std::vector<int64_t> new_shape) const;
};

std::string shape_str(const std::vector<int64_t>& shape);

class Context;
void upload(Context& ctx, const Tensor& t, const std::vector<float>& data);
std::vector<float> download(Context& ctx, const Tensor& t);

}  // namespace pagc
