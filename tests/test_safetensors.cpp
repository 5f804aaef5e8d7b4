// The safetensors reader and writer: round trips, the golden files, every malformed-file error,
// and exact F16/BF16 conversion.
// pagc-sanitize: file parser
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "network/weights/safetensors.h"
#include "network/weights/safetensors_writer.h"
#include "temp_dir.h"

using namespace pagc;

namespace {

std::string shared_dir() {
  if (const char* e = std::getenv("PAGC_SHARED_DIR")) return e;
  return "../shared";
}

// A private directory for the files these tests write, removed with what is left in it at exit.
std::string temp_dir() {
  static test::TempDir dir("test_safetensors.");
  return dir.path().string();
}

bool file_exists(const std::string& p) { return access(p.c_str(), F_OK) == 0; }

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// A file from a literal header and data bytes.
std::vector<std::uint8_t> make_file(const std::string& header, std::size_t data_bytes = 0) {
  // Sized once and copied into: GCC 12 misreads vector::insert's reallocation (-Wstringop-overread).
  std::vector<std::uint8_t> out(8 + header.size() + data_bytes, 0);
  const std::uint64_t n = header.size();
  for (int i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(n >> (8 * i));
  std::copy(header.begin(), header.end(), out.begin() + 8);
  return out;
}

std::vector<std::uint8_t> with_length(std::uint64_t n, std::size_t total) {
  std::vector<std::uint8_t> out(total, ' ');
  for (int i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(n >> (8 * i));
  return out;
}

// The Error message of opening `bytes`, or "" when it opens.
std::string open_error(const std::vector<std::uint8_t>& bytes, ErrorKind* kind = nullptr) {
  try {
    SafeTensors::open_memory(bytes.data(), bytes.size(), "t.safetensors");
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

#define EXPECT_OPEN_FAILS(bytes, text)                                                  \
  do {                                                                                  \
    ErrorKind kind_ = ErrorKind::Internal;                                              \
    const std::string msg_ = open_error(bytes, &kind_);                                 \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_;               \
    EXPECT_NE(msg_.find("safetensors 't.safetensors'"), std::string::npos) << msg_;      \
    EXPECT_EQ(kind_, ErrorKind::BadFile) << msg_;                                       \
  } while (0)

std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

std::vector<std::uint8_t> u16_bytes(const std::vector<std::uint16_t>& v) {
  std::vector<std::uint8_t> b;
  for (auto x : v) {
    b.push_back(static_cast<std::uint8_t>(x & 0xff));
    b.push_back(static_cast<std::uint8_t>(x >> 8));
  }
  return b;
}

}  // namespace

TEST(SafeTensors, RoundTripF32F16BF16AndMetadata) {
  SafeTensorsWriter w;
  const std::vector<float> a = {1.0f, -2.5f, 3.25f, 0.0f, 1e-3f, -7e4f};
  const std::vector<float> b = {0.5f, -0.125f, 2048.0f, 49152.0f};  // exact in F16 and BF16
  w.add("a", {2, 3}, a);
  w.add("b16", {4}, b, DType::F16);
  w.add("bb16", {2, 2}, b, DType::BF16);
  w.add("scalar", {}, {42.0f});
  w.add("empty", {0, 5}, {});
  w.set_metadata("pagc.config", "{\"embed_dim\":8}");
  w.set_metadata("note", "hello");
  const std::string path = temp_dir() + "/round.safetensors";
  w.write(path);
  EXPECT_FALSE(file_exists(path + ".tmp." + std::to_string(getpid())));

  const SafeTensors st = SafeTensors::open(path);
  EXPECT_EQ(st.size(), 5u);
  EXPECT_EQ(st.names(), (std::vector<std::string>{"a", "b16", "bb16", "scalar", "empty"}));  // file order
  EXPECT_TRUE(st.has("a"));
  EXPECT_FALSE(st.has("c"));
  EXPECT_EQ(st.info("a").dtype, DType::F32);
  EXPECT_EQ(st.info("a").shape, (Shape{2, 3}));
  EXPECT_EQ(st.info("b16").dtype, DType::F16);
  EXPECT_EQ(st.info("bb16").dtype, DType::BF16);
  EXPECT_EQ(st.float32("a"), a);  // bit-exact
  EXPECT_EQ(st.float32("b16"), b);
  EXPECT_EQ(st.float32("bb16"), b);
  EXPECT_EQ(st.float32("scalar"), std::vector<float>{42.0f});
  EXPECT_TRUE(st.float32("empty").empty());
  EXPECT_EQ(st.info("scalar").shape, Shape{});
  EXPECT_EQ(st.metadata().size(), 2u);
  EXPECT_EQ(st.metadata().at("note"), "hello");
  EXPECT_EQ(st.pagc_config(), "{\"embed_dim\":8}");
  EXPECT_NO_THROW(st.expect("a", {2, 3}));

  // The same bytes in memory give the same tensors; the data area starts 8-byte aligned.
  const auto bytes = w.serialize();
  EXPECT_EQ(bytes, read_bytes(path));
  std::uint64_t hlen = 0;
  std::memcpy(&hlen, bytes.data(), 8);
  EXPECT_EQ(hlen % 8, 0u);
  const SafeTensors mem = SafeTensors::open_memory(bytes.data(), bytes.size());
  EXPECT_EQ(mem.float32("a"), a);
  EXPECT_EQ(mem.path(), "<memory>");

  // Writing again replaces the file atomically.
  SafeTensorsWriter w2;
  w2.add("z", {1}, {9.0f});
  w2.write(path);
  EXPECT_EQ(SafeTensors::open(path).names(), std::vector<std::string>{"z"});
  unlink(path.c_str());
}

// add_copy: another file's tensor, any dtype, byte for byte; a name it lacks or already has is refused.
TEST(SafeTensors, WriterCopiesATensorOfAnotherFileUnchanged) {
  SafeTensorsWriter a;
  a.add("h", {2, 3}, {1.0f, -2.5f, 3.25f, 0.0f, 65504.0f, -1e-3f}, DType::F16);
  a.add_raw("n", DType::I64, {}, std::vector<std::uint8_t>{7, 0, 0, 0, 0, 0, 0, 1});
  const auto bytes_a = a.serialize();
  const SafeTensors src = SafeTensors::open_memory(bytes_a.data(), bytes_a.size());
  SafeTensorsWriter b;
  b.add_copy(src, "n");
  b.add_copy(src, "h");
  EXPECT_THROW(b.add_copy(src, "h"), Error);
  EXPECT_THROW(b.add_copy(src, "missing"), Error);
  const auto bytes_b = b.serialize();
  const SafeTensors dst = SafeTensors::open_memory(bytes_b.data(), bytes_b.size());
  ASSERT_EQ(dst.size(), 2u);
  for (const char* name : {"h", "n"}) {
    SCOPED_TRACE(name);
    const TensorInfo &s = src.info(name), &d = dst.info(name);
    EXPECT_EQ(d.dtype, s.dtype);
    EXPECT_EQ(d.shape, s.shape);
    ASSERT_EQ(d.end - d.begin, s.end - s.begin);
    EXPECT_EQ(std::memcmp(dst.raw_data(name), src.raw_data(name), s.end - s.begin), 0);
  }
}

TEST(SafeTensors, WriterRefusesBadInput) {
  SafeTensorsWriter w;
  w.add("a", {2}, {1.0f, 2.0f});
  EXPECT_THROW(w.add("a", {1}, {1.0f}), Error);
  EXPECT_THROW(w.add("b", {3}, {1.0f, 2.0f}), Error);
  EXPECT_THROW(w.add("c", {1}, {1.0f}, DType::I64), Error);
  EXPECT_THROW(w.add_raw("d", DType::I64, {2}, std::vector<std::uint8_t>(8)), Error);
  try {
    w.write("/nonexistent-dir/x.safetensors");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.safetensors"), std::string::npos) << e.what();
  }
}

TEST(SafeTensors, MissingTensorAndShapeMessages) {
  SafeTensorsWriter w;
  w.add("x", {2, 3}, std::vector<float>(6, 1.0f));
  const auto bytes = w.serialize();
  const SafeTensors st = SafeTensors::open_memory(bytes.data(), bytes.size(), "m.safetensors");
  try {
    st.expect("x", {3, 2});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile);
    EXPECT_NE(std::string(e.what()).find("tensor 'x': expected shape [3,2], found [2,3]"), std::string::npos) << e.what();
  }
  try {
    st.info("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no tensor 'nope'"), std::string::npos) << e.what();
  }
}

TEST(SafeTensors, NonFloatDtypeRefusedNamingTensorAndDtype) {
  SafeTensorsWriter w;
  w.add_raw("bn.num_batches_tracked", DType::I64, {}, std::vector<std::uint8_t>(8, 0));
  w.add_raw("w64", DType::F64, {2}, std::vector<std::uint8_t>(16, 0));
  const auto bytes = w.serialize();
  const SafeTensors st = SafeTensors::open_memory(bytes.data(), bytes.size());
  EXPECT_EQ(st.info("bn.num_batches_tracked").dtype, DType::I64);
  for (const auto& [name, dt] : {std::pair<std::string, std::string>{"bn.num_batches_tracked", "I64"}, {"w64", "F64"}}) {
    try {
      st.float32(name);
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Unsupported);
      const std::string m = e.what();
      EXPECT_NE(m.find("tensor '" + name + "' has dtype " + dt), std::string::npos) << m;
      EXPECT_NE(m.find("expected F32, F16 or BF16"), std::string::npos) << m;
    }
  }
}

TEST(SafeTensors, GoldenFilesOpenAndMatchTheirIndex) {
  int checked = 0;
  for (const char* cfg : {"tiny64", "small128"}) {
    const std::string dir = shared_dir() + "/golden/" + cfg;
    if (!file_exists(dir + "/pagcnet.safetensors")) continue;
    const SafeTensors st = SafeTensors::open(dir + "/pagcnet.safetensors");
    std::ifstream idx_file(dir + "/pagcnet.index.json");
    const auto idx = nlohmann::json::parse(idx_file);
    ASSERT_EQ(st.size(), idx["tensors"].size()) << cfg;
    const auto file = read_bytes(dir + "/pagcnet.safetensors");
    std::uint64_t hlen = 0;
    std::memcpy(&hlen, file.data(), 8);
    for (const auto& t : idx["tensors"]) {
      const std::string name = t["name"];
      ASSERT_TRUE(st.has(name)) << name;
      const TensorInfo& info = st.info(name);
      EXPECT_EQ(info.shape, t["shape"].get<Shape>()) << name;
      EXPECT_EQ(info.dtype, DType::F32) << name;
      EXPECT_EQ(8 + hlen + info.begin, t["offset"].get<std::uint64_t>()) << name;
      EXPECT_EQ(info.end - info.begin, t["nbytes"].get<std::uint64_t>()) << name;
      const auto v = st.float32(name);
      ASSERT_EQ(v.size() * 4, info.end - info.begin);
      EXPECT_EQ(std::memcmp(v.data(), file.data() + t["offset"].get<std::uint64_t>(), v.size() * 4), 0) << name;
    }
    EXPECT_NE(st.pagc_config().find("\"embed_dim\":8"), std::string::npos);
    ++checked;
  }
  if (!checked) GTEST_SKIP() << "no golden files under " << shared_dir() << "/golden";
}

TEST(SafeTensors, GoldenFileTruncated) {
  const std::string path = shared_dir() + "/golden/tiny64/pagcnet.safetensors";
  if (!file_exists(path)) GTEST_SKIP() << "no " << path;
  auto bytes = read_bytes(path);
  bytes.resize(bytes.size() - 100);
  EXPECT_OPEN_FAILS(bytes, "run past the end of the data area");
  bytes.resize(4000);  // inside the header
  EXPECT_OPEN_FAILS(bytes, "runs past the end of the file");
  bytes.resize(5);
  EXPECT_OPEN_FAILS(bytes, "file is 5 bytes, shorter than the 8-byte little-endian header length");
}

TEST(SafeTensors, BadFilesEachGiveAClearError) {
  EXPECT_OPEN_FAILS(std::vector<std::uint8_t>{}, "file is empty");
  EXPECT_OPEN_FAILS(std::vector<std::uint8_t>(3, 0), "file is 3 bytes, shorter than the 8-byte");
  EXPECT_OPEN_FAILS(with_length(1000, 100), "header length 1000 runs past the end of the file (92 bytes follow");
  EXPECT_OPEN_FAILS(with_length(0xffffffffffffffffull, 64), "header length 18446744073709551615 exceeds the limit");
  EXPECT_OPEN_FAILS(with_length((100ull << 20) + 1, 64), "exceeds the limit of 104857600 bytes");
  EXPECT_OPEN_FAILS(with_length(0, 8), "header length is 0");
  EXPECT_OPEN_FAILS(make_file("hello world"), "header is not valid JSON");
  EXPECT_OPEN_FAILS(make_file("{\"a\": "), "header is not valid JSON");
  EXPECT_OPEN_FAILS(make_file(std::string("{\"a\"\0\x01}", 7)), "header is not valid JSON");
  EXPECT_OPEN_FAILS(make_file("[1,2,3]"), "header is JSON but an array, expected an object");
  EXPECT_OPEN_FAILS(make_file("\"str\""), "header is JSON but a string, expected an object");
  EXPECT_OPEN_FAILS(make_file(std::string(20, '[') + std::string(20, ']')), "nests deeper than 8 levels");
  {  // Limits that bound the memory a hostile header can take.
    std::string shape = "[1";
    for (int i = 0; i < 64; ++i) shape += ",1";
    EXPECT_OPEN_FAILS(make_file("{\"a\":{\"dtype\":\"F32\",\"shape\":" + shape + "],\"data_offsets\":[0,4]}}", 4),
                      "header has an array of more than 64 entries");
    std::string many = "{";
    for (int i = 0; i <= 100001; ++i) many += (i ? ",\"" : "\"") + std::to_string(i) + "\":0";
    EXPECT_OPEN_FAILS(make_file(many + "}"), "header has more than 100000 entries in one object");
  }
  // A deep header of brackets hidden in a string is fine for the nesting check (and a bad entry).
  EXPECT_OPEN_FAILS(make_file("{\"x\": \"[[[[[[[[[[[[[\"}"), "tensor 'x': entry is a string, expected an object");

  const std::string ok_entry = R"("dtype":"F32","shape":[2],"data_offsets":[0,8])";
  EXPECT_EQ(open_error(make_file("{\"a\":{" + ok_entry + "}}", 8)), "");

  // Offsets.
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})", 4),
                    "tensor 'a': data_offsets [0,8) run past the end of the data area (4 bytes)");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,99999999999999]}})", 8),
                    "run past the end of the data area");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[8,0]}})", 8), "end before they begin");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,4]}})", 4),
                    "tensor 'a': data_offsets [0,4) hold 4 bytes but shape [2] of F32 needs 8");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0]}})", 8),
                    "data_offsets is an array of 1 entries, expected [begin, end]");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,-8]}})", 8),
                    "are not non-negative integers");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                              R"("b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})",
                              12),
                    "tensors 'a' [0,8) and 'b' [4,12) overlap");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                              R"("b":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})",
                              8),
                    "overlap");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                              R"("b":{"dtype":"F32","shape":[0],"data_offsets":[4,4]}})",
                              8),
                    "overlap");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})", 12),
                    "bytes [0,4) of the data area belong to no tensor");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})", 10),
                    "2 bytes after the last tensor belong to no tensor");

  // Dtypes and shapes.
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"Q4","shape":[2],"data_offsets":[0,8]}})", 8),
                    "tensor 'a': unknown dtype 'Q4' (known: BOOL, U8");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":7,"shape":[2],"data_offsets":[0,8]}})", 8),
                    "tensor 'a': dtype is a number, expected a string");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})", 8),
                    "tensor 'a': shape has a negative dimension -2");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2.5],"data_offsets":[0,8]}})", 8),
                    "tensor 'a': shape entry 2.5 is not a non-negative integer");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":"2","data_offsets":[0,8]}})", 8),
                    "tensor 'a': shape is a string, expected an array");
  EXPECT_OPEN_FAILS(
      make_file(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296,4],"data_offsets":[0,8]}})", 8),
      "has more elements than any file can hold");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F64","shape":[3],"data_offsets":[0,8]}})", 8),
                    "hold 8 bytes but shape [3] of F64 needs 24");
  // A zero dimension makes the tensor empty, however large the rest.
  EXPECT_EQ(open_error(make_file(R"({"a":{"dtype":"F32","shape":[0,9223372036854775807],"data_offsets":[0,0]}})")), "");

  // Entry structure.
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2]}})", 8), "tensor 'a': entry has no 'data_offsets'");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8],"x":1}})", 8),
                    "tensor 'a': unexpected field 'x'");
  EXPECT_OPEN_FAILS(make_file(R"({"a":[1]})"), "tensor 'a': entry is an array, expected an object");
  EXPECT_OPEN_FAILS(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                              R"("a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})",
                              8),
                    "header has the key 'a' twice");
  EXPECT_OPEN_FAILS(make_file(R"({"__metadata__":{"k":1}})"), "__metadata__ entry 'k' is a number, expected a string");
  EXPECT_OPEN_FAILS(make_file(R"({"__metadata__":[]})"), "__metadata__ is an array, expected an object");
  // Names from the file are printed safely.
  EXPECT_OPEN_FAILS(make_file("{\"a\\nb\":1}"), "tensor 'a\\x0ab': entry is a number");
}

TEST(SafeTensors, OpenReportsThePath) {
  try {
    SafeTensors::open("/no/such/file.safetensors");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile);
    EXPECT_NE(std::string(e.what()).find("safetensors '/no/such/file.safetensors': cannot open: No such file"),
              std::string::npos)
        << e.what();
  }
  const std::string empty = temp_dir() + "/empty.safetensors";
  std::ofstream(empty).close();
  try {
    SafeTensors::open(empty);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("file is empty"), std::string::npos) << e.what();
  }
  unlink(empty.c_str());
  try {
    SafeTensors::open(temp_dir());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  // A FIFO is refused at once rather than blocking the open.
  const std::string fifo = temp_dir() + "/fifo.safetensors";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    SafeTensors::open(fifo);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  unlink(fifo.c_str());
}

TEST(SafeTensors, Float16ConversionIsExact) {
  struct Case {
    std::uint16_t h;
    float f;
  };
  const Case cases[] = {
      {0x0000, 0.0f},
      {0x3c00, 1.0f},
      {0xc000, -2.0f},
      {0x3555, 0.333251953125f},
      {0x7bff, 65504.0f},                    // largest finite
      {0x0400, 6.103515625e-05f},            // 2^-14, smallest normal
      {0x0001, 5.9604644775390625e-08f},     // 2^-24, smallest subnormal
      {0x03ff, 6.0975551605224609375e-05f},  // largest subnormal, 1023·2^-24
      {0x8001, -5.9604644775390625e-08f},
      {0x7c00, std::numeric_limits<float>::infinity()},
      {0xfc00, -std::numeric_limits<float>::infinity()},
  };
  std::vector<std::uint16_t> raw;
  for (const auto& c : cases) raw.push_back(c.h);
  raw.push_back(0x8000);  // -0
  raw.push_back(0x7e00);  // NaN
  SafeTensorsWriter w;
  w.add_raw("h", DType::F16, {static_cast<std::int64_t>(raw.size())}, u16_bytes(raw));
  const auto bytes = w.serialize();
  const auto v = SafeTensors::open_memory(bytes.data(), bytes.size()).float32("h");
  for (std::size_t i = 0; i < std::size(cases); ++i) EXPECT_EQ(bits(v[i]), bits(cases[i].f)) << std::hex << cases[i].h;
  EXPECT_EQ(bits(v[std::size(cases)]), 0x80000000u);  // -0 keeps its sign
  EXPECT_TRUE(std::isnan(v[std::size(cases) + 1]));

  // Every non-NaN half survives half → float → half unchanged.
  for (std::uint32_t h = 0; h < 0x10000; ++h) {
    if ((h & 0x7c00) == 0x7c00 && (h & 0x3ff)) {
      EXPECT_TRUE(std::isnan(half_to_float(static_cast<std::uint16_t>(h))));
      EXPECT_TRUE(std::isnan(half_to_float(float_to_half(half_to_float(static_cast<std::uint16_t>(h))))));
      continue;
    }
    ASSERT_EQ(float_to_half(half_to_float(static_cast<std::uint16_t>(h))), h) << std::hex << h;
  }
  // Rounding to nearest, ties to even.
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3c00);      // tie → even (down)
  EXPECT_EQ(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);  // tie → even (up)
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11) + std::ldexp(1.0f, -20)), 0x3c01);
  EXPECT_EQ(float_to_half(65519.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);  // tie at the top rounds to Inf
  EXPECT_EQ(float_to_half(1e10f), 0x7c00);
  EXPECT_EQ(float_to_half(-1e10f), 0xfc00);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);  // tie → even (zero)
  EXPECT_EQ(float_to_half(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(float_to_half(std::ldexp(3.0f, -25)), 0x0002);  // 1.5 ulp tie → even
  EXPECT_EQ(float_to_half(std::ldexp(1023.5f, -24)), 0x0400);  // subnormal rounds up into normal
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::denorm_min()), 0x0000);
}

TEST(SafeTensors, BFloat16ConversionIsExact) {
  const std::vector<std::uint16_t> raw = {0x3f80, 0xbfc0, 0x4049, 0x7f7f, 0x0001, 0x0080, 0x7f80, 0xff80, 0x8000};
  const std::vector<float> want = {1.0f, -1.5f, 3.140625f, 3.38953139e38f, std::ldexp(1.0f, -133),
                                   std::ldexp(1.0f, -126), std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity(), -0.0f};
  SafeTensorsWriter w;
  w.add_raw("b", DType::BF16, {static_cast<std::int64_t>(raw.size())}, u16_bytes(raw));
  const auto bytes = w.serialize();
  const auto v = SafeTensors::open_memory(bytes.data(), bytes.size()).float32("b");
  ASSERT_EQ(v.size(), want.size());
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(bits(v[i]), bits(want[i])) << i;
  EXPECT_EQ(bits(bfloat16_to_float(0x7f7f)), 0x7f7f0000u);

  // The writer rounds fp32 to BF16 to nearest even.
  SafeTensorsWriter w2;
  w2.add("r", {3}, {1.0f + std::ldexp(1.0f, -8), 1.0f + 3 * std::ldexp(1.0f, -8), 1.0f + std::ldexp(1.5f, -8)},
         DType::BF16);
  const auto b2 = w2.serialize();
  const auto r = SafeTensors::open_memory(b2.data(), b2.size()).float32("r");
  EXPECT_EQ(r[0], 1.0f);
  EXPECT_EQ(r[1], 1.0f + std::ldexp(1.0f, -6));
  EXPECT_EQ(r[2], 1.0f + std::ldexp(1.0f, -7));
}

TEST(SafeTensors, CountsNonFiniteValues) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  SafeTensorsWriter w;
  w.add("f32", {5}, {1.0f, nan, 2.0f, -inf, 3.0f});
  w.add("f16", {3}, {1.0f, 2.0f, inf}, DType::F16);
  w.add("bf16", {2}, {nan, 0.0f}, DType::BF16);
  w.add("ok", {2}, {1.0f, std::numeric_limits<float>::max()});
  const auto bytes = w.serialize();
  const auto st = SafeTensors::open_memory(bytes.data(), bytes.size());
  std::uint64_t first = 99;
  EXPECT_EQ(st.count_nonfinite("f32", &first), 2u);
  EXPECT_EQ(first, 1u);
  EXPECT_EQ(st.count_nonfinite("f16", &first), 1u);
  EXPECT_EQ(first, 2u);
  EXPECT_EQ(st.count_nonfinite("bf16", &first), 1u);
  EXPECT_EQ(first, 0u);
  EXPECT_EQ(st.count_nonfinite("ok"), 0u);
}
