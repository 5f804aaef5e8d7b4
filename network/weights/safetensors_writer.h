#pragma once
// Writes safetensors files (docs/WEIGHTS.md) for tests and tools: F32, F16 (converted from fp32,
// round to nearest even) or raw bytes of any dtype, plus __metadata__. The header is padded with
// spaces to a multiple of 8 bytes so the data area starts aligned, as the reference writer does.
// write() is atomic: the bytes go to "<path>.tmp.<pid>", are flushed, then renamed over <path>.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "network/weights/safetensors.h"

namespace pagc {

class SafeTensorsWriter {
 public:
  // Stores `data` (numel(shape) floats) as F32, F16 or BF16. Throws Error(InvalidArgument) on a
  // duplicate name, a size mismatch or another dtype.
  void add(const std::string& name, const Shape& shape, const std::vector<float>& data,
           DType dtype = DType::F32);
  // Stores bytes as given, for any dtype (tests write I64 counters, F64 weights, ...).
  void add_raw(const std::string& name, DType dtype, const Shape& shape,
               const std::vector<std::uint8_t>& bytes);
  // Stores tensor `name` of another file unchanged (its dtype, shape and bytes).
  void add_copy(const SafeTensors& from, const std::string& name);
  void set_metadata(const std::string& key, const std::string& value);

  bool has(const std::string& name) const;
  // Tensors are laid out in the order they were added.
  std::vector<std::uint8_t> serialize() const;
  // Throws Error(BadFile) naming the path when it cannot be written.
  void write(const std::string& path) const;

 private:
  struct Entry {
    std::string name;
    DType dtype;
    Shape shape;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Entry> entries_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace pagc
