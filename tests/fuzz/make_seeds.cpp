// Regenerates the seed corpora: make_seeds <tests/fuzz/corpus>. The seeds are committed; run
// this only when the formats change. Small on purpose: the largest seed bounds libFuzzer's
// default input length.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/profile_document.h"
#include "network/model_config.h"
#include "network/weights/safetensors_writer.h"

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
  const std::string im = std::string(argv[1]) + "/image_decode/", lt = std::string(argv[1]) + "/layout_text/";
  for (const auto& d : {st, mc, im, lt}) std::filesystem::create_directories(d);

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

  // Images: tiny 2:1 PNG/JPEG in every pixel format the loader converts (each < 5 KB), and the
  // shapes it refuses.
  auto img = [](int w, int h, int type) {
    cv::Mat m(h, w, type);
    const int n = static_cast<int>(m.total() * m.channels());
    for (int i = 0; i < n; ++i) {
      if (m.depth() == CV_16U) reinterpret_cast<std::uint16_t*>(m.data)[i] = static_cast<std::uint16_t>(i * 2654435761u >> 16);
      else m.data[i] = static_cast<std::uint8_t>(i * 37 + (i / 7) * 11);
    }
    return m;
  };
  auto enc = [](const cv::Mat& m, const char* ext, std::vector<int> params = {}) {
    std::vector<std::uint8_t> b;
    cv::imencode(ext, m, b, params);
    return b;
  };
  put(im + "rgb_16x8.png", enc(img(16, 8, CV_8UC3), ".png"));
  put(im + "grey_16x8.png", enc(img(16, 8, CV_8UC1), ".png"));
  put(im + "rgba_16x8.png", enc(img(16, 8, CV_8UC4), ".png"));
  put(im + "rgb16_8x4.png", enc(img(8, 4, CV_16UC3), ".png"));
  put(im + "grey16_8x4.png", enc(img(8, 4, CV_16UC1), ".png"));
  put(im + "rgba16_8x4.png", enc(img(8, 4, CV_16UC4), ".png"));
  put(im + "rgb_32x16.jpg", enc(img(32, 16, CV_8UC3), ".jpg", {cv::IMWRITE_JPEG_QUALITY, 60}));
  put(im + "grey_32x16.jpg", enc(img(32, 16, CV_8UC1), ".jpg", {cv::IMWRITE_JPEG_QUALITY, 60}));
  put(im + "progressive_32x16.jpg",
      enc(img(32, 16, CV_8UC3), ".jpg", {cv::IMWRITE_JPEG_QUALITY, 50, cv::IMWRITE_JPEG_PROGRESSIVE, 1}));
  put(im + "rgb_1x1.png", enc(img(1, 1, CV_8UC3), ".png"));
  put(im + "rgb_12x9.jpg", enc(img(12, 9, CV_8UC3), ".jpg"));
  {
    auto b = enc(img(32, 16, CV_8UC3), ".jpg");
    b.resize(b.size() / 2);
    put(im + "truncated_32x16.jpg", b);
  }

  // Room layouts: HorizonNet corner text (a cuboid and an L-room with an occluded corner), its
  // inference JSON, and minimal MatterportLayout / ZInD files; each small.
  put_text(lt + "cuboid.txt", "3 10\n3 22\n19 9\n19 23\n35 10\n35 22\n51 9.5\n51 22.5\n");
  put_text(lt + "lroom_occluded.txt", "2 11\n2 21\n14 9\n14 23\n26 10\n26 22\n22.5 11\n22.5 21\n40 8\n40 24\n55 10\n55 22\n");
  put_text(lt + "bad_odd.txt", "1 2\n3 4\n5 6\n");
  put_text(lt + "uv.json",
           R"({"z0":50,"z1":-80,"uv":[[0.05,0.3],[0.05,0.7],[0.3,0.28],[0.3,0.72],[0.55,0.3],[0.55,0.7],[0.8,0.29],[0.8,0.71]]})");
  put_text(lt + "matterport.json",
           R"({"cameraHeight":1.6,"layoutHeight":2.8,"layoutPoints":{"points":[{"xyz":[1,0,1]},{"xyz":[-1,0,1]},)"
           R"({"xyz":[-1,0,-2]},{"xyz":[1,0,-2]}]},"layoutWalls":{"walls":[{"pointsIdx":[0,1]},{"pointsIdx":[1,2]},)"
           R"({"pointsIdx":[2,3]},{"pointsIdx":[3,0]}]}})");
  put_text(lt + "zind.json",
           R"({"scale_meters_per_coordinate":{"floor_01":2.5},"merger":{"floor_01":{"complete_room_0":{"partial_room_0":)"
           R"({"pano_1":{"camera_height":1.0,"ceiling_height":2.1,"floor_plan_transformation":{"scale":0.6},)"
           R"("layout_visible":{"vertices":[[1,1],[-1,1],[-1,-2],[1,-2]]}}}}}}})");

  // pagc profile --json documents: three dispatches over two runs, with and without peaks.
  const std::string pj = std::string(argv[1]) + "/profile_json/";
  std::filesystem::create_directories(pj);
  std::vector<std::vector<DispatchRecord>> runs(2);
  for (int r = 0; r < 2; ++r)
    for (int d = 0; d < 3; ++d) {
      DispatchRecord x;
      x.op = d == 2 ? "layer_norm" : "gemm";
      x.stage = d == 0 ? "enc.fc1" : d == 1 ? "enc.fc2" : "dec.norm";
      x.groups[0] = 4u << d;
      x.flops = 1000000u * (d + 1);
      x.bytes = 4096u << d;
      x.barrier_before = d > 0;
      x.gpu_ms = 0.5 + 0.25 * d + 0.1 * r;
      x.start_ms = d;
      x.declared_invocations = 64u << d;
      x.invocations = d == 1 ? -1 : static_cast<int64_t>(64u << d);
      runs[r].push_back(x);
    }
  ProfileDocument doc = profile_from_runs(runs, {{"device", "seed"}, {"model", "m"}, {"input", "8x16"}});
  put_text(pj + "no_peaks.json", profile_to_json(doc).dump());
  doc.has_peaks = true;
  doc.peaks.key = "seed";
  doc.peaks.fp32_gflops = 100;
  doc.peaks.read_gbps = 20;
  doc.peaks.texel_gbps = 30;
  doc.peaks.lines.push_back({"fp32", 100, "GFLOP/s", "fma chain"});
  put_text(pj + "with_peaks.json", profile_to_json(doc).dump());
  return 0;
}
