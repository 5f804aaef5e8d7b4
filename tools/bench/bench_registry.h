#pragma once
// The op benchmark's case registry. A case builds its op at a real shape and records its
// dispatches into a profiled Recording; the harness (bench_main.cpp) submits it warmup + runs
// times and reports GPU time from the timestamps, and GFLOP/s / GB/s from Dispatch.flops/bytes.
//
// Adding cases is one file, tools/bench/cases_<op>.cpp (CMake globs tools/bench/*.cpp):
//
//   #include "ops/layer_norm.h"
//   #include "tools/bench/bench_registry.h"
//   namespace pagc::bench {
//   namespace {
//   const Registrar cases([](Registry& r) {
//     for (int64_t L : {131072, 32768})
//       r.add("layer_norm", dims_str({L, 32}), [=](Bench& b) {
//         auto& op = b.make<ops::LayerNorm>(b.ctx(), ops::LayerNorm::Params{L, 32});
//         Tensor x = b.random({L, 32}), g = b.random({32}), beta = b.random({32});
//         op.record(b.rec(), x, g, beta, b.tensor({L, 32}));
//       });
//   });
//   }  // namespace
//   }  // namespace pagc::bench
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/arena.h"
#include "engine/context.h"
#include "engine/recording.h"
#include "engine/tensor.h"

namespace pagc::bench {

// What a case's body gets: the context, the recording to record into, and tensors / objects
// that live until the case's runs are over.
class Bench {
 public:
  Bench(Context& ctx, Arena& arena, Recording& rec) : ctx_(ctx), arena_(arena), rec_(rec) {}
  ~Bench();
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;

  Context& ctx() { return ctx_; }
  Recording& rec() { return rec_; }
  // Zero-filled / uniform [lo, hi) random tensors.
  Tensor tensor(std::vector<int64_t> shape);
  Tensor random(std::vector<int64_t> shape, float lo = -1.0f, float hi = 1.0f);
  // Keeps an object (an op, a helper) alive until the runs are over.
  template <class T, class... Args>
  T& make(Args&&... args) {
    auto p = std::make_shared<T>(std::forward<Args>(args)...);
    T& ref = *p;
    keep_.push_back(std::move(p));
    return ref;
  }
  // Free text for the table's "variant" column (e.g. which kernel and tile sizes ran).
  void note(std::string text) { note_ = std::move(text); }
  const std::string& note_text() const { return note_; }

 private:
  Context& ctx_;
  Arena& arena_;
  Recording& rec_;
  std::vector<Tensor> tensors_;
  std::vector<std::shared_ptr<void>> keep_;
  std::string note_;
  uint32_t seed_ = 1;
};

struct Case {
  std::string op;     // e.g. "gemm/fast"
  std::string shape;  // e.g. "131072x32x32"
  std::function<void(Bench&)> body;
  std::string label() const { return op + " " + shape; }
};

class Registry {
 public:
  void add(std::string op, std::string shape, std::function<void(Bench&)> body);
  const std::vector<Case>& cases() const { return cases_; }

 private:
  std::vector<Case> cases_;
};

// All cases of all registrars, in registration order within a file.
Registry& registry();

// A static Registrar in a cases_*.cpp file adds that file's cases at start-up.
struct Registrar {
  explicit Registrar(const std::function<void(Registry&)>& add) { add(registry()); }
};

// "131072x32x32"
std::string dims_str(const std::vector<int64_t>& dims);

}  // namespace pagc::bench
