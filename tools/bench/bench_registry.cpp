#include "tools/bench/bench_registry.h"

#include <random>

namespace pagc::bench {

Bench::~Bench() {
  keep_.clear();
  for (const Tensor& t : tensors_) arena_.release(t.range);
}

Tensor Bench::tensor(std::vector<int64_t> shape) {
  Tensor t{{}, std::move(shape)};
  t.range = arena_.allocate(t.bytes());
  tensors_.push_back(t);
  upload(ctx_, t, std::vector<float>(static_cast<size_t>(t.numel()), 0.0f));
  return t;
}

Tensor Bench::random(std::vector<int64_t> shape, float lo, float hi) {
  Tensor t{{}, std::move(shape)};
  t.range = arena_.allocate(t.bytes());
  tensors_.push_back(t);
  std::mt19937 rng(seed_++);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(static_cast<size_t>(t.numel()));
  for (float& x : v) x = dist(rng);
  upload(ctx_, t, v);
  return t;
}

void Registry::add(std::string op, std::string shape, std::function<void(Bench&)> body) {
  cases_.push_back({std::move(op), std::move(shape), std::move(body)});
}

Registry& registry() {
  static Registry r;
  return r;
}

std::string dims_str(const std::vector<int64_t>& dims) {
  std::string s;
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? "x" : "") + std::to_string(dims[i]);
  return s;
}

}  // namespace pagc::bench
