// ModelConfig: pagc.config parsing, shape inference, validation, and the expected tensor list
// checked against the golden files and the official PanoFormer state dict.
// pagc-sanitize: file parser
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "network/model_config.h"
#include "network/weights/safetensors.h"
#include "network/weights/safetensors_writer.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string shared_dir() {
  if (const char* e = std::getenv("PAGC_SHARED_DIR")) return e;
  return "../shared";
}

bool file_exists(const std::string& p) { return access(p.c_str(), F_OK) == 0; }

std::string golden(const std::string& cfg) { return shared_dir() + "/golden/" + cfg + "/pagcnet.safetensors"; }

#define REQUIRE_GOLDEN(cfg) \
  if (!file_exists(golden(cfg))) GTEST_SKIP() << "no " << golden(cfg)

SafeTensors reopen(const SafeTensorsWriter& w, const std::string& label = "m.safetensors") {
  const auto bytes = w.serialize();
  return SafeTensors::open_memory(bytes.data(), bytes.size(), label);
}

// A copy of `st` (tensors kept by `keep`, edited by `edit`), metadata optional.
SafeTensorsWriter copy_of(const SafeTensors& st, const std::function<bool(const std::string&)>& keep,
                          bool with_metadata = true) {
  SafeTensorsWriter w;
  for (const auto& n : st.names()) {
    if (!keep(n)) continue;
    w.add(n, st.info(n).shape, st.float32(n));
  }
  if (with_metadata)
    for (const auto& [k, v] : st.metadata()) w.set_metadata(k, v);
  return w;
}

bool all(const std::string&) { return true; }
bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::string error_of(const std::function<void()>& f, ErrorKind* kind = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

#define EXPECT_FAILS_WITH(expr, text, want_kind)                              \
  do {                                                                        \
    ErrorKind kind_ = ErrorKind::Internal;                                    \
    const std::string msg_ = error_of([&] { (void)(expr); }, &kind_);         \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_;     \
    EXPECT_EQ(kind_, want_kind) << msg_;                                      \
  } while (0)

// A complete synthetic model for a config, every value finite.
SafeTensorsWriter synthetic(const ModelConfig& c) {
  SafeTensorsWriter w;
  int k = 0;
  for (const auto& t : expected_tensors(c)) {
    std::vector<float> v(static_cast<std::size_t>(shape_numel(t.shape)));
    for (auto& x : v) x = 0.01f * static_cast<float>((k++ % 17) - 8);
    w.add(t.name, t.shape, v);
  }
  w.set_metadata("pagc.config", to_json(c));
  return w;
}

ModelConfig small_config() {
  ModelConfig c;
  c.img_h = 32;
  c.embed_dim = 4;
  c.depths = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  c.heads = {1, 1, 2, 2, 4, 4, 2, 2, 1};
  c.layout_dim = 16;
  c.transen = {1, 2, 8};
  c.pose_hidden = 4;
  return c;
}

// Parameters per part ("backbone", "seg_bg", "seg_ir", "layout", "pose", "total"). BatchNorm
// running statistics and the TransEn `pos` tables are buffers, not parameters.
std::map<std::string, std::int64_t> count_params(const ModelConfig& c) {
  std::map<std::string, std::int64_t> params;
  for (const auto& t : expected_tensors(c)) {
    const bool buffer = t.optional || t.name.find("running_") != std::string::npos;
    if (buffer) continue;
    const std::string part = starts_with(t.name, "seg_bg.")   ? "seg_bg"
                             : starts_with(t.name, "seg_ir.") ? "seg_ir"
                             : starts_with(t.name, "layout.") ? "layout"
                             : starts_with(t.name, "pose.")   ? "pose"
                                                              : "backbone";
    params[part] += shape_numel(t.shape);
    params["total"] += shape_numel(t.shape);
  }
  return params;
}

}  // namespace

TEST(ModelConfig, DefaultsAreThoseOfTheSpec) {
  const ModelConfig c;
  EXPECT_EQ(c.img_h, 512);
  EXPECT_EQ(c.embed_dim, 32);
  EXPECT_EQ(c.depths, (std::array<int, 9>{2, 2, 2, 2, 2, 2, 2, 2, 2}));
  EXPECT_EQ(c.heads, (std::array<int, 9>{1, 2, 4, 8, 16, 16, 8, 4, 2}));
  EXPECT_EQ(c.mlp_ratio, 4.0);
  EXPECT_EQ(c.input_norm, InputNorm::ImageNet);
  EXPECT_EQ(c.layout_dim, 1024);
  EXPECT_EQ(c.transen.layers, 1);
  EXPECT_EQ(c.transen.heads, 8);
  EXPECT_EQ(c.transen.ffn, 2048);
  EXPECT_EQ(c.pose_hidden, 256);
  EXPECT_NO_THROW(validate(c));
  // docs/spec/PAGCNET.md §3 counts parameters per part.
  std::map<std::string, std::int64_t> params = count_params(c);
  EXPECT_EQ(params["backbone"], 20381183);
  EXPECT_EQ(params["seg_bg"], 37633);
  EXPECT_EQ(params["seg_ir"], 37633);
  EXPECT_EQ(params["layout"], 10423744);
  EXPECT_EQ(params["pose"], 9898946);
  EXPECT_EQ(params["total"], 40779139);
}

TEST(ModelConfig, BackboneMatchesOfficialPanoFormerStateDict) {
  // The official key list lives in the source tree (tests/data/official_keys/README.md).
  const std::string path = test::source_dir() + "/tests/data/official_keys/panoformer_state_dict.txt";
  std::ifstream f(path);
  ASSERT_TRUE(f) << "cannot read " << path;
  std::vector<std::pair<std::string, Shape>> official;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ls(line);
    std::string name, dims;
    if (!(ls >> name >> dims)) continue;
    Shape s;
    std::istringstream ds(dims);
    std::string d;
    while (std::getline(ds, d, 'x')) s.push_back(std::stoll(d));
    official.emplace_back(name, s);
  }
  ModelConfig c;  // embed 32 defaults
  c.decoders = {false, false, false};
  const auto ours = expected_tensors(c);
  ASSERT_EQ(ours.size(), official.size());
  for (std::size_t i = 0; i < ours.size(); ++i) {
    EXPECT_EQ(ours[i].name, official[i].first) << i;  // same order as the official state dict
    EXPECT_EQ(ours[i].shape, official[i].second) << ours[i].name;
    EXPECT_FALSE(ours[i].optional);
  }
  std::int64_t params = 0;
  for (const auto& t : ours) params += shape_numel(t.shape);
  EXPECT_EQ(params, 20381183);  // docs/spec/PAGCNET.md §3
}

TEST(ModelConfig, GoldenConfigsParseAndTheExpectedListIsExactlyTheFile) {
  int checked = 0;
  for (const char* cfg : {"tiny64", "small128"}) {
    if (!file_exists(golden(cfg))) continue;
    const SafeTensors st = SafeTensors::open(golden(cfg));
    std::vector<std::string> warnings;
    const ModelConfig c = load_model_config(st, &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    const int blocks = std::string(cfg) == "tiny64" ? 1 : 2;
    EXPECT_EQ(c.img_h, std::string(cfg) == "tiny64" ? 64 : 128);
    EXPECT_EQ(c.embed_dim, 8);
    for (int s = 0; s < kStages; ++s) EXPECT_EQ(c.depths[s], blocks);
    EXPECT_EQ(c.heads, (std::array<int, 9>{1, 2, 4, 8, 16, 16, 8, 4, 2}));
    EXPECT_EQ(c.layout_dim, 64);
    EXPECT_EQ(c.transen.ffn, 128);
    EXPECT_EQ(c.transen.heads, 8);
    EXPECT_EQ(c.pose_hidden, 32);
    EXPECT_TRUE(c.decoders.region && c.decoders.layout && c.decoders.pose);
    EXPECT_TRUE(c.fixed_input_size());

    // Every expected tensor (optional ones included: the golden files carry `pos`, not the
    // LayoutEstimator biases) is in the file with that shape, and nothing else is.
    std::map<std::string, Shape> want;
    for (const auto& t : expected_tensors(c)) {
      if (t.optional && !st.has(t.name)) {
        EXPECT_NE(t.name.find("pred_"), std::string::npos) << t.name;  // only the biases are absent
        continue;
      }
      want[t.name] = t.shape;
    }
    EXPECT_EQ(want.size(), st.size());
    // The index's parameter counts and state-dict size (which has the num_batches_tracked
    // counters the safetensors file leaves out).
    std::ifstream idx_file(shared_dir() + "/golden/" + cfg + "/pagcnet.index.json");
    const auto idx = nlohmann::json::parse(idx_file);
    const auto params = count_params(c);
    for (const char* part : {"backbone", "seg_bg", "seg_ir", "layout", "pose", "total"})
      EXPECT_EQ(params.at(part), idx["params"][part].get<std::int64_t>()) << cfg << " " << part;
    EXPECT_EQ(st.size() + ignored_tensors(c).size(), idx["params"]["state_dict_tensors"].get<std::size_t>());
    for (const auto& n : st.names()) {
      ASSERT_TRUE(want.count(n)) << "unexpected " << n;
      EXPECT_EQ(st.info(n).shape, want[n]) << n;
    }
    ++checked;
  }
  if (!checked) GTEST_SKIP() << "no golden files under " << shared_dir();
}

TEST(ModelConfig, EverythingIsInferredWithoutPagcConfig) {
  int checked = 0;
  for (const char* cfg : {"tiny64", "small128"}) {
    if (!file_exists(golden(cfg))) continue;
    const SafeTensors st = SafeTensors::open(golden(cfg));
    const ModelConfig with = load_model_config(st);
    const SafeTensors bare = reopen(copy_of(st, all, /*with_metadata=*/false));
    std::vector<std::string> warnings;
    const ModelConfig inferred = load_model_config(bare, &warnings);
    EXPECT_EQ(to_json(inferred), to_json(with)) << cfg;
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("no pagc.config"), std::string::npos) << warnings[0];

    // Without `pos` the input height still comes from the EHC kernels.
    const SafeTensors nopos =
        reopen(copy_of(st, [](const std::string& n) { return n.find("horizon_refine.pos") == std::string::npos; }, false));
    EXPECT_EQ(load_model_config(nopos).img_h, with.img_h);
    ++checked;
  }
  if (!checked) GTEST_SKIP() << "no golden files";
}

TEST(ModelConfig, BackboneOnlyCheckpointGivesDepthOnly) {
  REQUIRE_GOLDEN("tiny64");
  const SafeTensors st = SafeTensors::open(golden("tiny64"));
  auto backbone = [](const std::string& n) {
    return !starts_with(n, "seg_") && !starts_with(n, "layout.") && !starts_with(n, "pose.");
  };
  const SafeTensors bb = reopen(copy_of(st, backbone, false), "panoformer.safetensors");
  std::vector<std::string> warnings;
  const ModelConfig c = load_model_config(bb, &warnings);
  EXPECT_FALSE(c.decoders.region || c.decoders.layout || c.decoders.pose);
  EXPECT_FALSE(c.fixed_input_size());
  EXPECT_EQ(c.embed_dim, 8);
  EXPECT_NE(describe(c).find("decoders: depth only (backbone-only checkpoint)"), std::string::npos) << describe(c);
  EXPECT_NO_THROW(validate_input_size(c, 256, 512));
  EXPECT_NO_THROW(validate_input_size(c, 64, 128));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].find("transen"), std::string::npos) << warnings[0];  // irrelevant without decoders

  // The full model is tied to its size.
  const ModelConfig full = load_model_config(st);
  EXPECT_NO_THROW(validate_input_size(full, 64, 128));
  EXPECT_FAILS_WITH(validate_input_size(full, 128, 256), "layout decoder was built for 64x128",
                    ErrorKind::InvalidArgument);
}

TEST(ModelConfig, ParsesFieldsWarnsOnUnknownAndNamesWrongTypes) {
  std::vector<std::string> w;
  const ModelConfig c = parse_model_config(
      R"({"img_h":256,"embed_dim":16,"depths":[1,2,3,4,5,4,3,2,1],"mlp_ratio":2,"input_norm":"none",)"
      R"("transen":{"layers":2,"heads":4,"ffn":512,"dropout":0.1},"pose_hidden":64,"color":"red"})",
      &w);
  EXPECT_EQ(c.img_h, 256);
  EXPECT_EQ(c.embed_dim, 16);
  EXPECT_EQ(c.depths, (std::array<int, 9>{1, 2, 3, 4, 5, 4, 3, 2, 1}));
  EXPECT_EQ(c.heads, ModelConfig{}.heads);  // default kept
  EXPECT_EQ(c.mlp_ratio, 2.0);
  EXPECT_EQ(c.input_norm, InputNorm::None);
  EXPECT_EQ(c.layout_dim, 1024);
  EXPECT_EQ(c.transen.layers, 2);
  EXPECT_EQ(c.transen.heads, 4);
  EXPECT_EQ(c.transen.ffn, 512);
  EXPECT_EQ(c.pose_hidden, 64);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "pagc.config: unknown field 'color' ignored");
  EXPECT_EQ(w[1], "pagc.config: unknown field 'transen.dropout' ignored");
  EXPECT_EQ(to_json(parse_model_config(to_json(c))), to_json(c));

  const ErrorKind bad = ErrorKind::BadFile;
  EXPECT_FAILS_WITH(parse_model_config(R"({"img_h":"512"})"), "pagc.config: 'img_h' must be an integer, found a string", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"img_h":512.0})"), "'img_h' must be an integer, found a non-integer number", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"img_h":99999999999})"), "'img_h' = 99999999999 is out of range", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"depths":[2,2]})"), "'depths' must be an array of 9 integers, found an array of 2", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"heads":[1,2,4,8,16,16,8,4,"2"]})"), "'heads[8]' must be an integer", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"mlp_ratio":"4"})"), "'mlp_ratio' must be a number", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"input_norm":"caffe"})"), "'input_norm' must be \"imagenet\" or \"none\", found \"caffe\"", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"transen":[1,8,2048]})"), "'transen' must be an object", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"transen":{"ffn":null}})"), "'transen.ffn' must be an integer, found null", bad);
  EXPECT_FAILS_WITH(parse_model_config("{\"img_h\":"), "pagc.config: not valid JSON", bad);
  EXPECT_FAILS_WITH(parse_model_config("[1]"), "pagc.config: must be a JSON object, found an array", bad);
  EXPECT_FAILS_WITH(parse_model_config(R"({"x":[[[[[[1]]]]]]})"), "nests deeper than", bad);
}

TEST(ModelConfig, ValidationNamesTheField) {
  const ErrorKind inv = ErrorKind::InvalidArgument;
  auto with = [](const std::function<void(ModelConfig&)>& f) {
    ModelConfig c;
    f(c);
    return c;
  };
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.img_h = 500; })), "img_h must be a multiple of 32", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.img_h = 0; })), "found 0", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.embed_dim = -1; })), "embed_dim must be in [1, 4096], found -1", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.depths[3] = 0; })), "depths[3] (encoderlayer_3, 256 channels) must be in [1, 64], found 0", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.heads[4] = 3; })), "heads[4] (conv, 512 channels) must be a positive divisor of the channels, found 3", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.mlp_ratio = 0.01; })), "gives a LeFF hidden width of 0 at encoderlayer_0", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.mlp_ratio = -1; })), "mlp_ratio must be in (0, 64], found -1", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.transen.heads = 3; })), "transen.heads must be a positive divisor of layout_dim 1024, found 3", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.embed_dim = 7; c.heads.fill(1); })), "embed_dim must be even with a layout or pose decoder", inv);
  EXPECT_FAILS_WITH(validate(with([](ModelConfig& c) { c.pose_hidden = 0; })), "pose_hidden must be in", inv);
  // Decoder fields do not matter without the decoders.
  EXPECT_NO_THROW(validate(with([](ModelConfig& c) {
    c.decoders = {true, false, false};
    c.transen.heads = 3;
    c.pose_hidden = 0;
  })));

  const ModelConfig c;
  EXPECT_FAILS_WITH(validate_input_size(c, 500, 1000), "input height 500 must be a multiple of 32", inv);
  EXPECT_FAILS_WITH(validate_input_size(c, 512, 512), "the width must be twice the height", inv);
  EXPECT_NO_THROW(validate_input_size(c, 512, 1024));
}

TEST(ModelConfig, ConfigThatContradictsTheShapesIsReported) {
  REQUIRE_GOLDEN("tiny64");
  const SafeTensors st = SafeTensors::open(golden("tiny64"));
  SafeTensorsWriter w = copy_of(st, all, false);
  w.set_metadata("pagc.config", R"({"img_h":128,"transen":{"heads":8}})");
  ErrorKind kind{};
  const std::string msg = error_of([&] { load_model_config(reopen(w, "wrong.safetensors")); }, &kind);
  EXPECT_EQ(kind, ErrorKind::BadFile);
  EXPECT_NE(msg.find("safetensors 'wrong.safetensors': tensors do not match the model (PAGCNet input 128x256"), std::string::npos) << msg;
  EXPECT_NE(msg.find("with the wrong shape: 'layout.decoder.ghc_lst.0.7.weight' expected [4,1,32,1], found [4,1,16,1]"),
            std::string::npos) << msg;

  SafeTensorsWriter bad = copy_of(st, all, false);
  bad.set_metadata("pagc.config", R"({"img_h":100})");
  EXPECT_FAILS_WITH(load_model_config(reopen(bad, "b.safetensors")),
                    "safetensors 'b.safetensors': model config: img_h must be a multiple of 32", ErrorKind::BadFile);
  SafeTensorsWriter bad2 = copy_of(st, all, false);
  bad2.set_metadata("pagc.config", R"({"depths":7})");
  EXPECT_FAILS_WITH(load_model_config(reopen(bad2, "b.safetensors")),
                    "safetensors 'b.safetensors': pagc.config: 'depths' must be an array of 9 integers", ErrorKind::BadFile);
}

TEST(ModelConfig, MissingExtraWrongShapeWrongDtypeAndNonFiniteTensors) {
  const ModelConfig c = small_config();
  const SafeTensors good = reopen(synthetic(c));
  EXPECT_EQ(to_json(load_model_config(good)), to_json(c));

  // Missing: one message naming every missing tensor.
  {
    auto drop = [](const std::string& n) { return n != "conv.blocks.0.norm1.weight" && n != "pose.head.2.bias"; };
    SafeTensorsWriter w = copy_of(good, drop);
    EXPECT_FAILS_WITH(load_model_config(reopen(w)), "2 missing: 'conv.blocks.0.norm1.weight', 'pose.head.2.bias'",
                      ErrorKind::BadFile);
  }
  // Extra.
  {
    SafeTensorsWriter w = copy_of(good, all);
    w.add("layout.extra.weight", {2}, {1.0f, 2.0f});
    w.add("encoderlayer_0.blocks.1.norm1.weight", {4}, std::vector<float>(4, 1.0f));
    SafeTensorsWriter w2 = w;
    w2.set_metadata("pagc.config", R"({"depths":[1,1,1,1,1,1,1,1,1]})");  // pins the depth
    const std::string msg = error_of([&] { load_model_config(reopen(w2)); });
    EXPECT_NE(msg.find("2 unexpected: 'encoderlayer_0.blocks.1.norm1.weight', 'layout.extra.weight'"), std::string::npos) << msg;
    // Without a config the extra block raises the inferred depth: then block 1 is incomplete.
    SafeTensorsWriter w3 = copy_of(reopen(w), all, false);
    const std::string m3 = error_of([&] { load_model_config(reopen(w3)); });
    EXPECT_NE(m3.find("19 missing: 'encoderlayer_0.blocks.1.norm1.bias'"), std::string::npos) << m3;
    EXPECT_NE(m3.find("1 unexpected: 'layout.extra.weight'"), std::string::npos) << m3;
  }
  // Wrong shape.
  {
    SafeTensorsWriter w;
    for (const auto& n : good.names()) {
      if (n == "seg_ir.proj.3.weight") w.add(n, {1, 8, 9}, std::vector<float>(72, 0.5f));
      else w.add(n, good.info(n).shape, good.float32(n));
    }
    w.set_metadata("pagc.config", to_json(c));
    EXPECT_FAILS_WITH(load_model_config(reopen(w)),
                      "1 with the wrong shape: 'seg_ir.proj.3.weight' expected [1,8,3,3], found [1,8,9]", ErrorKind::BadFile);
  }
  // Wrong dtype (a weight stored as F64 or I64) is refused naming tensor and dtype.
  {
    SafeTensorsWriter w;
    for (const auto& n : good.names()) {
      if (n == "input_proj.proj.0.bias") w.add_raw(n, DType::F64, {4}, std::vector<std::uint8_t>(32, 0));
      else if (n == "pose.head.2.bias") w.add_raw(n, DType::I64, {2}, std::vector<std::uint8_t>(16, 0));
      else w.add(n, good.info(n).shape, good.float32(n));
    }
    w.set_metadata("pagc.config", to_json(c));
    EXPECT_FAILS_WITH(load_model_config(reopen(w)),
                      "2 weight(s) with a dtype the engine cannot use (expected F32, F16 or BF16): "
                      "'input_proj.proj.0.bias' is F64, 'pose.head.2.bias' is I64",
                      ErrorKind::Unsupported);
  }
  // NaN / Inf: rejected, naming the tensor.
  {
    SafeTensorsWriter w;
    for (const auto& n : good.names()) {
      auto v = good.float32(n);
      if (n == "decoderlayer_3.blocks.0.norm2.bias") v[3] = std::numeric_limits<float>::quiet_NaN();
      if (n == "layout.decoder.fuse.1.running_var") v[0] = std::numeric_limits<float>::infinity();
      w.add(n, good.info(n).shape, v, n.find("layout") == 0 ? DType::F16 : DType::F32);
    }
    w.set_metadata("pagc.config", to_json(c));
    EXPECT_FAILS_WITH(load_model_config(reopen(w)),
                      "weights must be finite, but 2 tensor(s) hold NaN or Inf: 'decoderlayer_3.blocks.0.norm2.bias' has 1 "
                      "(first at flat index 3), 'layout.decoder.fuse.1.running_var' has 1 (first at flat index 0)",
                      ErrorKind::BadFile);
  }
}

TEST(ModelConfig, OptionalAndIgnoredTensorsAndMixedDtypes) {
  const ModelConfig c = small_config();
  const SafeTensors good = reopen(synthetic(c));
  SafeTensorsWriter w;
  for (const auto& n : good.names()) {
    if (n.find("horizon_refine.pos") != std::string::npos || n.find("pred_cor.bias") != std::string::npos) continue;
    w.add(n, good.info(n).shape, good.float32(n), n.find("pose.") == 0 ? DType::BF16 : DType::F16);
  }
  for (const auto& n : ignored_tensors(c)) w.add_raw(n, DType::I64, {}, std::vector<std::uint8_t>(8, 0));
  w.set_metadata("pagc.config", to_json(c));
  EXPECT_EQ(to_json(load_model_config(reopen(w))), to_json(c));
  EXPECT_EQ(ignored_tensors(c).size(), 2u + 2 * 9 + 1);  // 2 Segmenters, 2 × (8 EHC + fuse), Upsample1D

  // A counter without its BatchNorm is unexpected.
  SafeTensorsWriter w2 = copy_of(good, all);
  w2.add_raw("conv.blocks.0.norm1.num_batches_tracked", DType::I64, {}, std::vector<std::uint8_t>(8, 0));
  EXPECT_FAILS_WITH(load_model_config(reopen(w2)), "1 unexpected: 'conv.blocks.0.norm1.num_batches_tracked'", ErrorKind::BadFile);
}

TEST(ModelConfig, DecodersFollowTheKeys) {
  const ModelConfig c = small_config();
  const SafeTensors good = reopen(synthetic(c));
  // Layout only.
  const SafeTensors layout_only = reopen(copy_of(good, [](const std::string& n) {
    return !starts_with(n, "pose.") && !starts_with(n, "seg_");
  }));
  const ModelConfig lc = load_model_config(layout_only);
  EXPECT_FALSE(lc.decoders.region);
  EXPECT_TRUE(lc.decoders.layout);
  EXPECT_FALSE(lc.decoders.pose);
  EXPECT_NE(describe(lc).find("decoders: depth, layout"), std::string::npos) << describe(lc);
  // Pose only, no config: sizes inferred from the pose decoder.
  const SafeTensors pose_only = reopen(copy_of(good, [](const std::string& n) {
    return !starts_with(n, "layout.") && !starts_with(n, "seg_");
  }, false));
  std::vector<std::string> warnings;
  const ModelConfig pc = load_model_config(pose_only, &warnings);
  EXPECT_TRUE(pc.decoders.pose);
  EXPECT_EQ(pc.img_h, 32);
  EXPECT_EQ(pc.layout_dim, 16);
  EXPECT_EQ(pc.transen.ffn, 8);
  EXPECT_EQ(pc.pose_hidden, 4);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("transen.heads 8 assumed"), std::string::npos) << warnings[0];
  // Half a region decoder: the other Segmenter is reported missing.
  const SafeTensors half = reopen(copy_of(good, [](const std::string& n) { return !starts_with(n, "seg_ir."); }));
  EXPECT_FAILS_WITH(load_model_config(half), "8 missing: 'seg_ir.proj.0.weight'", ErrorKind::BadFile);
}
