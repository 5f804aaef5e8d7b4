#pragma once
// NumPy .npy files of float32 (format 1.0, https://numpy.org/doc/stable/reference/generated/
// numpy.lib.format.html). The writer produces exactly the bytes np.save writes for a C-ordered
// float32 array (compared byte for byte with numpy 1.24 in the tests; older numpy wrote fewer
// padding spaces): magic "\x93NUMPY", version 1.0, a little-endian uint16 header length, the
// dict "{'descr': '<f4', 'fortran_order': False, 'shape': (H, W), }", numpy's spare spaces for
// in-place growth of the first axis (21 − digits of shape[0]), space padding and a final '\n' so
// that magic + version + length + header is a multiple of 64 bytes; then the values,
// little-endian, row-major. Values are stored bit for bit: NaN and ±inf stay as they are.
//
// The reader accepts any file numpy writes for a float32 C-ordered array (versions 1.0, 2.0,
// 3.0, any key order, any padding, single or double quotes) and rejects everything else with one
// line naming the file and the problem: bad magic, unknown version, truncated header, a dict
// that is not exactly {descr, fortran_order, shape}, a dtype other than '<f4', Fortran order, a
// negative or overflowing shape, or a payload shorter or longer than the shape says.
#include <cstdint>
#include <string>
#include <vector>

namespace pagc::output {

struct NpyArrayF32 {
  std::vector<int64_t> shape;  // () for a scalar
  std::vector<float> values;   // row-major (C order)
};

// The whole file for a C-ordered float32 array of `shape` (values.size() must match).
std::vector<uint8_t> encode_npy_f32(const std::vector<float>& values, const std::vector<int64_t>& shape);
// Shape (height, width); atomic (atomic_file.h). Throws Error(InvalidArgument) on a size mismatch.
void write_npy_f32(const std::string& path, const std::vector<float>& values, int width, int height);

// `name` only labels messages. Throws Error(BadFile).
NpyArrayF32 parse_npy_f32(const std::vector<uint8_t>& bytes, const std::string& name);
NpyArrayF32 read_npy_f32(const std::string& path);

}  // namespace pagc::output
