#include "panorama/output/npy_writer.h"

#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "base/error.h"
#include "base/atomic_file.h"
#include "panorama/output/grid_check.h"

namespace pagc::output {

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLen = 6;
constexpr size_t kAlign = 64;
constexpr size_t kGrowthAxisMaxDigits = 21;  // numpy.lib.format.GROWTH_AXIS_MAX_DIGITS

std::string shape_repr(const std::vector<int64_t>& shape) {  // Python's repr of a tuple
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

void put_u32le(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32le(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// Recursive-descent reader of the header's Python literal: a dict of string keys whose values
// are strings, True/False or tuples of non-negative integers.
class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  NpyArrayF32 parse_dict() {
    NpyArrayF32 out;
    bool have_descr = false, have_order = false, have_shape = false;
    expect('{');
    while (true) {
      skip_ws();
      if (peek() == '}') { ++i_; break; }
      const std::string key = parse_string();
      expect(':');
      if (key == "descr") {
        if (have_descr) fail("key 'descr' appears twice");
        have_descr = true;
        skip_ws();
        if (peek() != '\'' && peek() != '"')
          fail("'descr' is not a simple dtype string (structured dtypes are not float32)");
        const std::string d = parse_string();
        if (d == ">f4") fail("dtype '>f4' is big-endian float32; expected '<f4'");
        if (d != "<f4") fail("dtype '" + d + "' is not float32; expected '<f4'");
      } else if (key == "fortran_order") {
        if (have_order) fail("key 'fortran_order' appears twice");
        have_order = true;
        if (parse_bool()) fail("the array is in Fortran order; expected fortran_order False (C order)");
      } else if (key == "shape") {
        if (have_shape) fail("key 'shape' appears twice");
        have_shape = true;
        out.shape = parse_shape();
      } else {
        fail("unexpected key '" + key + "' (expected descr, fortran_order and shape)");
      }
      skip_ws();
      if (peek() == ',') { ++i_; continue; }
      if (peek() == '}') { ++i_; break; }
      fail("expected ',' or '}' in the header dict");
    }
    if (!have_descr || !have_order || !have_shape)
      fail(std::string("the header dict lacks ") +
           (!have_descr ? "'descr'" : !have_order ? "'fortran_order'" : "'shape'"));
    skip_ws();
    if (i_ != s_.size()) fail("unexpected text after the header dict");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(ErrorKind::BadFile, "bad .npy file '" + name_ + "': " + why);
  }
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void expect(char c) {
    skip_ws();
    if (peek() != c) fail(std::string("expected '") + c + "' in the header dict");
    ++i_;
  }
  std::string parse_string() {
    skip_ws();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted key or value in the header dict");
    ++i_;
    std::string v;
    while (i_ < s_.size() && s_[i_] != q) {
      if (s_[i_] == '\\') fail("escape sequences are not expected in the header dict");
      v += s_[i_++];
    }
    if (i_ >= s_.size()) fail("unterminated string in the header dict");
    ++i_;
    return v;
  }
  bool parse_bool() {
    skip_ws();
    if (s_.compare(i_, 4, "True") == 0) { i_ += 4; return true; }
    if (s_.compare(i_, 5, "False") == 0) { i_ += 5; return false; }
    fail("'fortran_order' is not True or False");
  }
  std::vector<int64_t> parse_shape() {
    std::vector<int64_t> shape;
    expect('(');
    while (true) {
      skip_ws();
      if (peek() == ')') { ++i_; break; }
      if (!std::isdigit(static_cast<unsigned char>(peek())))
        fail("'shape' must be a tuple of non-negative integers");
      int64_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        const int d = s_[i_++] - '0';
        if (v > (std::numeric_limits<int64_t>::max() - d) / 10) fail("a 'shape' entry overflows");
        v = v * 10 + d;
      }
      if (peek() == 'L') ++i_;  // Python 2 long literal
      shape.push_back(v);
      skip_ws();
      if (peek() == ',') { ++i_; continue; }
      if (peek() == ')') {
        ++i_;
        // "(5)" is an int in Python, not a tuple; numpy writes "(5,)".
        if (shape.size() == 1) fail("'shape' (n) is not a tuple; expected (n,)");
        break;
      }
      fail("expected ',' or ')' in 'shape'");
    }
    return shape;
  }

  const std::string& s_;
  const std::string& name_;
  size_t i_ = 0;
};

}  // namespace

std::vector<uint8_t> encode_npy_f32(const std::vector<float>& values, const std::vector<int64_t>& shape) {
  uint64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) throw Error(ErrorKind::InvalidArgument, "encode_npy_f32: negative shape " + shape_repr(shape));
    n *= static_cast<uint64_t>(d);
  }
  if (n != values.size())
    throw Error(ErrorKind::InvalidArgument, "encode_npy_f32: shape " + shape_repr(shape) + " holds " +
                                                std::to_string(n) + " values, got " +
                                                std::to_string(values.size()));
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape_repr(shape) + ", }";
  if (!shape.empty()) header.append(kGrowthAxisMaxDigits - std::to_string(shape[0]).size(), ' ');
  const size_t hlen = header.size() + 1;  // + '\n'
  // magic, version, uint16 length, header: numpy pads a full 64 when already aligned
  const size_t pad = kAlign - (kMagicLen + 2 + 2 + hlen) % kAlign;
  header.append(pad, ' ');
  header += '\n';
  if (header.size() > 0xffff)
    throw Error(ErrorKind::InvalidArgument, "encode_npy_f32: shape " + shape_repr(shape) +
                                                " needs a header too long for format 1.0");

  std::vector<uint8_t> out(kMagicLen + 4 + header.size() + 4 * values.size());
  std::memcpy(out.data(), kMagic, kMagicLen);
  out[6] = 1;
  out[7] = 0;
  out[8] = static_cast<uint8_t>(header.size() & 0xff);
  out[9] = static_cast<uint8_t>(header.size() >> 8);
  std::memcpy(out.data() + 10, header.data(), header.size());
  uint8_t* p = out.data() + 10 + header.size();
  for (float f : values) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32le(p, bits);
    p += 4;
  }
  return out;
}

void write_npy_f32(const std::string& path, const std::vector<float>& values, int width, int height) {
  require_grid("write_npy_f32", path, values.size(), width, height);
  write_file_atomic(path, encode_npy_f32(values, {height, width}));
}

NpyArrayF32 parse_npy_f32(const std::vector<uint8_t>& bytes, const std::string& name) {
  auto fail = [&](const std::string& why) {
    throw Error(ErrorKind::BadFile, "bad .npy file '" + name + "': " + why);
  };
  if (bytes.size() < kMagicLen + 2 || std::memcmp(bytes.data(), kMagic, kMagicLen) != 0)
    fail("missing the \\x93NUMPY magic (not a .npy file)");
  const int major = bytes[6], minor = bytes[7];
  if ((major < 1 || major > 3) || minor != 0)
    fail("format version " + std::to_string(major) + "." + std::to_string(minor) +
         " is not 1.0, 2.0 or 3.0");
  const size_t len_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < kMagicLen + 2 + len_bytes) fail("truncated before the header length");
  const size_t hlen = major == 1 ? size_t(bytes[8]) | size_t(bytes[9]) << 8 : get_u32le(bytes.data() + 8);
  const size_t data_at = kMagicLen + 2 + len_bytes + hlen;
  if (data_at > bytes.size())
    fail("header of " + std::to_string(hlen) + " bytes runs past the end of the file (" +
         std::to_string(bytes.size()) + " bytes)");
  const std::string header(reinterpret_cast<const char*>(bytes.data()) + kMagicLen + 2 + len_bytes, hlen);
  if (header.empty() || header.back() != '\n') fail("the header does not end with a newline");
  for (unsigned char c : header)
    if (c >= 0x80 || (c < 0x20 && c != '\n' && c != '\t' && c != '\r')) fail("the header is not plain ASCII text");

  NpyArrayF32 out = HeaderParser(header, name).parse_dict();
  uint64_t n = 1;
  for (int64_t d : out.shape) {
    if (d != 0 && n > std::numeric_limits<uint64_t>::max() / 4 / static_cast<uint64_t>(d))
      fail("shape " + shape_repr(out.shape) + " overflows");
    n *= static_cast<uint64_t>(d);
  }
  const uint64_t payload = bytes.size() - data_at;
  if (payload != 4 * n)
    fail("shape " + shape_repr(out.shape) + " needs " + std::to_string(4 * n) + " bytes of float32 data, the file has " +
         std::to_string(payload));
  out.values.resize(n);
  const uint8_t* p = bytes.data() + data_at;
  for (uint64_t i = 0; i < n; ++i, p += 4) {
    const uint32_t bits = get_u32le(p);
    std::memcpy(&out.values[i], &bits, 4);
  }
  return out;
}

NpyArrayF32 read_npy_f32(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorKind::BadFile, "cannot read .npy file '" + path + "': " + std::strerror(errno));
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw Error(ErrorKind::BadFile, "cannot read .npy file '" + path + "': read error");
  return parse_npy_f32(bytes, path);
}

}  // namespace pagc::output
