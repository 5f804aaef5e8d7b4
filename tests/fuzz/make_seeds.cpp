// Regenerates the seed corpora: make_seeds <tests/fuzz/corpus>. The seeds are committed; run
// this only when the formats change. Small on purpose: the largest seed bounds libFuzzer's
// default input length.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline/model_config.h"
#include "pipeline/safetensors_writer.h"

using namespace pagc;

namespace {

void put(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void put_text(const std::string& path, const std::string& s) { put(path, std::vector<std::uint8_t>(s.begin(), s.end())); }

std::vector<std::uint8_t> raw(const std::string& header, std::size_t data) {
  std::vector<std::uint8_t> out(8);
  for (int i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(header.size()) >> (8 * i));
  out.insert(out.end(), header.begin(), header.end());
  out.resize(out.size() + data, 0);
  return out;
}

SafeTensorsWriter model(const ModelConfig& c, DType dt) {
  SafeTensorsWriter w;
  int k = 0;
  for (const auto& t : expected_tensors(c)) {
    std::vector<float> v(static_cast<std::size_t>(shape_numel(t.shape)));
    for (auto& x : v) x = 0.125f * static_cast<float>((k++ % 9) - 4);
    w.add(t.name, t.shape, v, dt);
  }
  w.set_metadata("pagc.config", to_json(c));
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <corpus dir>\n");
    return 2;
  }
  const std::string st = std::string(argv[1]) + "/safetensors/", mc = std::string(argv[1]) + "/model_config/";

  SafeTensorsWriter two;
  two.add("a", {2, 3}, {1, 2, 3, 4, 5, 6});
  two.add("b", {2}, {0.5f, -0.5f});
  two.set_metadata("note", "seed");
  put(st + "valid_two_f32.safetensors", two.serialize());

  SafeTensorsWriter dt;
  dt.add("h", {3}, {1.0f, -2.0f, 65504.0f}, DType::F16);
  dt.add("b", {2}, {1.5f, -0.0f}, DType::BF16);
  dt.add_raw("n", DType::I64, {}, std::vector<std::uint8_t>(8, 1));
  dt.add_raw("d", DType::F64, {1}, std::vector<std::uint8_t>(8, 0));
  dt.add_raw("u", DType::U8, {3}, {1, 2, 3});
  dt.add("e", {0, 4}, {});
  put(st + "valid_dtypes.safetensors", dt.serialize());

  // The smallest complete PAGCNet (every decoder), stored as BF16, and a truncated copy.
  ModelConfig full;
  full.img_h = 32;
  full.embed_dim = 2;
  full.depths.fill(1);
  full.heads.fill(1);
  full.mlp_ratio = 0.5;
  full.layout_dim = 2;
  full.transen = {1, 1, 2};
  full.pose_hidden = 1;
  const auto full_bytes = model(full, DType::BF16).serialize();
  put(st + "model_full_bf16.safetensors", full_bytes);
  const auto dt_bytes = dt.serialize();
  put(st + "bad_truncated.safetensors",
      std::vector<std::uint8_t>(dt_bytes.begin(), dt_bytes.begin() + static_cast<long>(dt_bytes.size() - 5)));

  const std::string e = R"("dtype":"F32","shape":[2],"data_offsets":)";
  put(st + "bad_overlap.safetensors", raw("{\"a\":{" + e + "[0,8]},\"b\":{" + e + "[4,12]}}", 12));
  put(st + "bad_gap.safetensors", raw("{\"a\":{" + e + "[4,12]}}", 12));
  put(st + "bad_range.safetensors", raw("{\"a\":{" + e + "[0,8]}}", 4));
  put(st + "bad_dtype.safetensors", raw(R"({"a":{"dtype":"F4","shape":[2],"data_offsets":[0,1]}})", 1));
  put(st + "bad_shape.safetensors", raw(R"({"a":{"dtype":"F32","shape":[-1,2],"data_offsets":[0,8]}})", 8));
  put(st + "bad_not_json.safetensors", raw("{\"a\": nope}", 0));
  put(st + "bad_array.safetensors", raw("[{\"a\":1}]", 0));
  put(st + "bad_metadata.safetensors", raw(R"({"__metadata__":{"pagc.config":{"img_h":64}}})", 0));
  put(st + "bad_config.safetensors", raw(R"({"__metadata__":{"pagc.config":"{\"img_h\":\"x\",\"depths\":[1]}"}})", 0));
  std::vector<std::uint8_t> huge(16, ' ');
  for (int i = 0; i < 8; ++i) huge[i] = 0xff;
  put(st + "bad_huge_length.safetensors", huge);

  put_text(mc + "defaults.json", to_json(ModelConfig{}));
  put_text(mc + "tiny.json", to_json(full));
  put_text(mc + "partial.json", R"({"embed_dim":16,"transen":{"heads":4,"x":1},"extra":[1,2]})");
  put_text(mc + "bad_types.json", R"({"img_h":"512","depths":[2,2],"mlp_ratio":null,"input_norm":"caffe"})");
  put_text(mc + "bad_values.json", R"({"img_h":100,"heads":[3,3,3,3,3,3,3,3,3],"mlp_ratio":1e-9})");
  return 0;
}
