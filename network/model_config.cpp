#include "network/model_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include "base/json_integer.h"

namespace pagc {

const std::array<const char*, kStages> kStageNames = {
    "encoderlayer_0", "encoderlayer_1", "encoderlayer_2", "encoderlayer_3", "conv",
    "decoderlayer_0", "decoderlayer_1", "decoderlayer_2", "decoderlayer_3"};

namespace {

using json = nlohmann::json;

constexpr int kMaxConfigJsonDepth = 4;  // {"transen": {...}, "depths": [...]} nests 2
constexpr std::size_t kListMax = 8;     // names per category in a mismatch message

[[noreturn]] void config_fail(const std::string& msg) {
  throw Error(ErrorKind::BadFile, "pagc.config: " + msg);
}

[[noreturn]] void invalid(const std::string& msg) {
  throw Error(ErrorKind::InvalidArgument, "model config: " + msg);
}

const char* json_type(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_float: return "a non-integer number";
    default: return "a number";
  }
}

int get_int(const json& v, const std::string& field) {
  if (!v.is_number_integer())
    config_fail("'" + field + "' must be an integer, found " + json_type(v));
  if (const auto i = json_integer<int>(v)) return *i;
  config_fail("'" + field + "' = " + v.dump() + " is out of range");
}

std::array<int, kStages> get_array9(const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != kStages)
    config_fail("'" + field + "' must be an array of 9 integers, found " +
                (v.is_array() ? "an array of " + std::to_string(v.size()) : std::string(json_type(v))));
  std::array<int, kStages> r{};
  for (int i = 0; i < kStages; ++i) r[i] = get_int(v[i], field + "[" + std::to_string(i) + "]");
  return r;
}

std::string int_list(const std::array<int, kStages>& a) {
  std::string s = "[";
  for (int i = 0; i < kStages; ++i) s += (i ? "," : "") + std::to_string(a[i]);
  return s + "]";
}

std::string fmt_double(double d) {
  std::ostringstream o;
  o << d;
  return o.str();
}

// "a", "b", ... and N more
std::string name_list(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < kListMax; ++i) s += (i ? ", " : "") + items[i];
  if (items.size() > kListMax) s += " and " + std::to_string(items.size() - kListMax) + " more";
  return s;
}

std::string quoted(const std::string& name) { return "'" + printable(name) + "'"; }

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

// The N of "<prefix>N." at the start of name, for N up to 6 digits; -1 otherwise.
int index_after(const std::string& name, const std::string& prefix) {
  if (!starts_with(name, prefix)) return -1;
  std::size_t i = prefix.size();
  int v = 0, digits = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && digits < 7) {
    v = v * 10 + (name[i] - '0');
    ++i;
    ++digits;
  }
  if (digits == 0 || digits > 6 || i >= name.size() || name[i] != '.') return -1;
  if (digits > 1 && name[prefix.size()] == '0') return -1;  // "01" is not a module index
  return v;
}

// Dimension `axis` of a tensor if it exists and fits an int, else nothing.
std::optional<int> dim_of(const SafeTensors& st, const std::string& name, std::size_t axis) {
  if (!st.has(name)) return std::nullopt;
  const Shape& s = st.info(name).shape;
  if (axis >= s.size() || s[axis] <= 0 || s[axis] > std::numeric_limits<int>::max()) return std::nullopt;
  return static_cast<int>(s[axis]);
}

// Number of consecutive modules "<prefix>N." (max N + 1), 0 when none.
int count_modules(const std::vector<std::string>& names, const std::string& prefix) {
  int n = 0;
  for (const auto& name : names) {
    const int i = index_after(name, prefix);
    if (i >= 0 && i + 1 > n) n = i + 1;
  }
  return n;
}

void add(std::vector<TensorSpec>& out, std::string name, Shape shape, bool optional = false) {
  out.push_back({std::move(name), std::move(shape), optional});
}

void add_bn(std::vector<TensorSpec>& out, const std::string& p, std::int64_t c) {
  for (const char* f : {"weight", "bias", "running_mean", "running_var"}) add(out, p + "." + f, {c});
}

void add_block(std::vector<TensorSpec>& out, const std::string& p, std::int64_t c, std::int64_t m,
               std::int64_t hidden) {
  add(out, p + ".norm1.weight", {c});
  add(out, p + ".norm1.bias", {c});
  add(out, p + ".dattn.q_proj.weight", {c, c});
  add(out, p + ".dattn.q_proj.bias", {c});
  add(out, p + ".dattn.k_proj.weight", {c, c});
  add(out, p + ".dattn.k_proj.bias", {c});
  add(out, p + ".dattn.offset_proj.weight", {m * 18, c});
  add(out, p + ".dattn.offset_proj.bias", {m * 18});
  add(out, p + ".dattn.A_proj.weight", {m * 9, c});
  add(out, p + ".dattn.A_proj.bias", {m * 9});
  add(out, p + ".dattn.wm_proj.weight", {c, c});
  add(out, p + ".dattn.wm_proj.bias", {c});
  add(out, p + ".norm2.weight", {c});
  add(out, p + ".norm2.bias", {c});
  add(out, p + ".mlp.linear1.0.weight", {hidden, c});
  add(out, p + ".mlp.linear1.0.bias", {hidden});
  add(out, p + ".mlp.dwconv.0.weight", {hidden, 1, 3, 3});
  add(out, p + ".mlp.dwconv.0.bias", {hidden});
  add(out, p + ".mlp.linear2.0.weight", {c, hidden});
  add(out, p + ".mlp.linear2.0.bias", {c});
}

void add_stage(std::vector<TensorSpec>& out, const ModelConfig& c, int s) {
  for (int b = 0; b < c.depths[s]; ++b)
    add_block(out, std::string(kStageNames[s]) + ".blocks." + std::to_string(b), c.stage_channels(s),
              c.heads[s], c.mlp_hidden(s));
}

// HoHoNet EHC + TransEn, shared by the layout and pose decoders (prefix "layout." / "pose.").
void add_ehc_transen(std::vector<TensorSpec>& out, const ModelConfig& c, const std::string& p) {
  const std::int64_t d = c.layout_dim, f = c.transen.ffn;
  std::int64_t concat = 0;
  for (int i = 0; i < 4; ++i) {
    const std::int64_t cin = 2LL * c.embed_dim << i;  // pool_i channels
    const std::int64_t mid = cin / 4;
    const std::int64_t h = c.img_h / (4 << i);        // pool_i height
    const std::string g = p + "decoder.ghc_lst." + std::to_string(i);
    add(out, g + ".0.1.weight", {mid, cin, 3, 3});
    add_bn(out, g + ".1", mid);
    add(out, g + ".4.1.weight", {mid, mid, 3, 3});
    add_bn(out, g + ".5", mid);
    add(out, g + ".7.weight", {mid, 1, h, 1});
    concat += mid;
  }
  add(out, p + "decoder.fuse.0.weight", {d, concat, 1, 1});
  add_bn(out, p + "decoder.fuse.1", d);
  add(out, p + "horizon_refine.pos", {1, d, c.img_h / 2}, true);  // W/4 positions
  for (int l = 0; l < c.transen.layers; ++l) {
    const std::string t = p + "horizon_refine.transen.layers." + std::to_string(l);
    add(out, t + ".self_attn.in_proj_weight", {3 * d, d});
    add(out, t + ".self_attn.in_proj_bias", {3 * d});
    add(out, t + ".self_attn.out_proj.weight", {d, d});
    add(out, t + ".self_attn.out_proj.bias", {d});
    add(out, t + ".linear1.weight", {f, d});
    add(out, t + ".linear1.bias", {f});
    add(out, t + ".linear2.weight", {d, f});
    add(out, t + ".linear2.bias", {d});
    add(out, t + ".norm1.weight", {d});
    add(out, t + ".norm1.bias", {d});
    add(out, t + ".norm2.weight", {d});
    add(out, t + ".norm2.bias", {d});
  }
}

std::vector<std::string> batchnorms(const ModelConfig& c) {
  std::vector<std::string> r;
  if (c.decoders.region)
    for (const char* s : {"seg_bg", "seg_ir"}) r.push_back(std::string(s) + ".proj.1");
  for (const char* p : {"layout.", "pose."}) {
    if ((p[0] == 'l' && !c.decoders.layout) || (p[0] == 'p' && !c.decoders.pose)) continue;
    for (int i = 0; i < 4; ++i)
      for (const char* k : {".1", ".5"}) r.push_back(std::string(p) + "decoder.ghc_lst." + std::to_string(i) + k);
    r.push_back(std::string(p) + "decoder.fuse.1");
    if (p[0] == 'l') r.push_back("layout.emb_shared_latent.2");
  }
  return r;
}

std::string decoder_list(const Decoders& d) {
  std::string s = "depth";
  if (d.region) s += ", region";
  if (d.layout) s += ", layout";
  if (d.pose) s += ", pose";
  return s;
}

}  // namespace

const char* input_norm_name(InputNorm n) { return n == InputNorm::ImageNet ? "imagenet" : "none"; }

int ModelConfig::mlp_hidden(int stage) const {
  const double h = stage_channels(stage) * mlp_ratio;
  if (!(h >= 0) || h > kMaxWidth) return 0;  // rejected by validate()
  return static_cast<int>(h);
}

ModelConfigJson parse_config_json(const std::string& text, std::vector<std::string>* warnings) {
  json j;
  try {
    j = json::parse(text, [](int depth, json::parse_event_t, json&) {
      if (depth > kMaxConfigJsonDepth)
        config_fail("nests deeper than " + std::to_string(kMaxConfigJsonDepth) + " levels");
      return true;
    });
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
    config_fail("not valid JSON: " + printable(what));
  }
  if (!j.is_object()) config_fail(std::string("must be a JSON object, found ") + json_type(j));

  ModelConfigJson r;
  auto warn = [&](const std::string& field) {
    if (warnings) warnings->push_back("pagc.config: unknown field '" + printable(field) + "' ignored");
  };
  for (const auto& item : j.items()) {
    const std::string& k = item.key();
    const json& v = item.value();
    if (k == "img_h") r.img_h = get_int(v, k);
    else if (k == "embed_dim") r.embed_dim = get_int(v, k);
    else if (k == "depths") r.depths = get_array9(v, k);
    else if (k == "heads") r.heads = get_array9(v, k);
    else if (k == "mlp_ratio") {
      if (!v.is_number()) config_fail("'mlp_ratio' must be a number, found " + std::string(json_type(v)));
      r.mlp_ratio = v.get<double>();
    } else if (k == "input_norm") {
      if (!v.is_string()) config_fail("'input_norm' must be \"imagenet\" or \"none\", found " + std::string(json_type(v)));
      const auto& s = v.get_ref<const std::string&>();
      if (s == "imagenet") r.input_norm = InputNorm::ImageNet;
      else if (s == "none") r.input_norm = InputNorm::None;
      else config_fail("'input_norm' must be \"imagenet\" or \"none\", found \"" + printable(s) + "\"");
    } else if (k == "layout_dim") r.layout_dim = get_int(v, k);
    else if (k == "pose_hidden") r.pose_hidden = get_int(v, k);
    else if (k == "transen") {
      if (!v.is_object()) config_fail("'transen' must be an object {layers, heads, ffn}, found " + std::string(json_type(v)));
      for (const auto& t : v.items()) {
        const std::string f = "transen." + t.key();
        if (t.key() == "layers") r.transen_layers = get_int(t.value(), f);
        else if (t.key() == "heads") r.transen_heads = get_int(t.value(), f);
        else if (t.key() == "ffn") r.transen_ffn = get_int(t.value(), f);
        else warn(f);
      }
    } else {
      warn(k);
    }
  }
  return r;
}

namespace {

ModelConfig apply(const ModelConfigJson& g, ModelConfig c) {
  if (g.img_h) c.img_h = *g.img_h;
  if (g.embed_dim) c.embed_dim = *g.embed_dim;
  if (g.depths) c.depths = *g.depths;
  if (g.heads) c.heads = *g.heads;
  if (g.mlp_ratio) c.mlp_ratio = *g.mlp_ratio;
  if (g.input_norm) c.input_norm = *g.input_norm;
  if (g.layout_dim) c.layout_dim = *g.layout_dim;
  if (g.transen_layers) c.transen.layers = *g.transen_layers;
  if (g.transen_heads) c.transen.heads = *g.transen_heads;
  if (g.transen_ffn) c.transen.ffn = *g.transen_ffn;
  if (g.pose_hidden) c.pose_hidden = *g.pose_hidden;
  return c;
}

}  // namespace

ModelConfig parse_model_config(const std::string& text, std::vector<std::string>* warnings) {
  return apply(parse_config_json(text, warnings), ModelConfig{});
}

std::string to_json(const ModelConfig& c) {
  nlohmann::ordered_json j;
  j["img_h"] = c.img_h;
  j["embed_dim"] = c.embed_dim;
  j["depths"] = c.depths;
  j["heads"] = c.heads;
  j["mlp_ratio"] = c.mlp_ratio;
  j["input_norm"] = input_norm_name(c.input_norm);
  j["layout_dim"] = c.layout_dim;
  j["transen"] = {{"layers", c.transen.layers}, {"heads", c.transen.heads}, {"ffn", c.transen.ffn}};
  j["pose_hidden"] = c.pose_hidden;
  return j.dump();
}

void validate(const ModelConfig& c) {
  if (c.img_h < 32 || c.img_h > kMaxImgH || c.img_h % 32 != 0)
    invalid("img_h must be a multiple of 32 in [32, " + std::to_string(kMaxImgH) + "] (the input is img_h x 2·img_h), found " +
            std::to_string(c.img_h));
  if (c.embed_dim < 1 || c.embed_dim > kMaxEmbedDim)
    invalid("embed_dim must be in [1, " + std::to_string(kMaxEmbedDim) + "], found " + std::to_string(c.embed_dim));
  if (!std::isfinite(c.mlp_ratio) || c.mlp_ratio <= 0 || c.mlp_ratio > 64)
    invalid("mlp_ratio must be in (0, 64], found " + fmt_double(c.mlp_ratio));
  for (int s = 0; s < kStages; ++s) {
    const std::string stage = "[" + std::to_string(s) + "] (" + kStageNames[s] + ", " +
                              std::to_string(c.stage_channels(s)) + " channels)";
    if (c.depths[s] < 1 || c.depths[s] > kMaxBlocks)
      invalid("depths" + stage + " must be in [1, " + std::to_string(kMaxBlocks) + "], found " +
              std::to_string(c.depths[s]));
    if (c.heads[s] < 1 || c.stage_channels(s) % c.heads[s] != 0)
      invalid("heads" + stage + " must be a positive divisor of the channels, found " + std::to_string(c.heads[s]));
    const double hidden = c.stage_channels(s) * c.mlp_ratio;
    if (hidden < 1 || hidden > kMaxWidth)
      invalid("mlp_ratio " + fmt_double(c.mlp_ratio) + " gives a LeFF hidden width of " +
              std::to_string(static_cast<long long>(hidden)) + " at " + kStageNames[s] + " (" +
              std::to_string(c.stage_channels(s)) + " channels), expected 1 to " + std::to_string(kMaxWidth));
  }
  if (c.decoders.layout || c.decoders.pose) {
    if (c.embed_dim % 2 != 0)
      invalid("embed_dim must be even with a layout or pose decoder (EHC reduces the 2·embed_dim channels of pool_0 by 4), found " +
              std::to_string(c.embed_dim));
    if (c.layout_dim < 1 || c.layout_dim > kMaxWidth)
      invalid("layout_dim must be in [1, " + std::to_string(kMaxWidth) + "], found " + std::to_string(c.layout_dim));
    if (c.transen.layers < 1 || c.transen.layers > kMaxBlocks)
      invalid("transen.layers must be in [1, " + std::to_string(kMaxBlocks) + "], found " + std::to_string(c.transen.layers));
    if (c.transen.heads < 1 || c.layout_dim % c.transen.heads != 0)
      invalid("transen.heads must be a positive divisor of layout_dim " + std::to_string(c.layout_dim) + ", found " +
              std::to_string(c.transen.heads));
    if (c.transen.ffn < 1 || c.transen.ffn > kMaxWidth)
      invalid("transen.ffn must be in [1, " + std::to_string(kMaxWidth) + "], found " + std::to_string(c.transen.ffn));
  }
  if (c.decoders.pose && (c.pose_hidden < 1 || c.pose_hidden > kMaxWidth))
    invalid("pose_hidden must be in [1, " + std::to_string(kMaxWidth) + "], found " + std::to_string(c.pose_hidden));
}

void validate_input_size(const ModelConfig& c, int h, int w) {
  validate(c);
  if (h < 32 || h % 32 != 0 || h > kMaxImgH)
    throw Error(ErrorKind::InvalidArgument, "input height " + std::to_string(h) +
                                                " must be a multiple of 32 in [32, " + std::to_string(kMaxImgH) + "]");
  if (w != 2 * h)
    throw Error(ErrorKind::InvalidArgument, "input " + std::to_string(h) + "x" + std::to_string(w) +
                                                ": the width must be twice the height (equirectangular 2:1)");
  if (c.fixed_input_size() && h != c.img_h)
    throw Error(ErrorKind::InvalidArgument,
                "input " + std::to_string(h) + "x" + std::to_string(w) + ": this model's " +
                    (c.decoders.layout ? "layout" : "pose") + " decoder was built for " + std::to_string(c.img_h) + "x" +
                    std::to_string(2 * c.img_h) + " (EHC kernel heights, TransEn table); only a backbone-only model runs at other sizes");
}

std::vector<TensorSpec> expected_tensors(const ModelConfig& c) {
  validate(c);
  std::vector<TensorSpec> out;
  const std::int64_t C = c.embed_dim;
  // Backbone, in the official state-dict order (tests/data/official_keys/panoformer_state_dict.txt).
  add(out, "input_proj.proj.0.weight", {C, 3, 3, 3});
  add(out, "input_proj.proj.0.bias", {C});
  add(out, "output_proj.proj.0.weight", {1, 2 * C, 3, 3});
  add(out, "output_proj.proj.0.bias", {1});
  for (int s = 0; s < 4; ++s) {
    add_stage(out, c, s);
    const std::string d = "dowsample_" + std::to_string(s) + ".conv.0.";
    add(out, d + "weight", {2 * C << s, C << s, 4, 4});
    add(out, d + "bias", {2 * C << s});
  }
  add_stage(out, c, 4);
  for (int s = 0; s < 4; ++s) {
    // upsample_s reads the previous stage (16C, 16C, 8C, 4C) and gives the skip's width.
    const std::int64_t in = c.stage_channels(4 + s);
    const std::int64_t outc = (8 * C) >> s;
    const std::string u = "upsample_" + std::to_string(s) + ".deconv.0.";
    add(out, u + "weight", {in, outc, 2, 2});  // ConvTranspose2d [in, out, kh, kw]
    add(out, u + "bias", {outc});
    add_stage(out, c, 5 + s);
  }
  if (c.decoders.region) {
    for (const char* seg : {"seg_bg", "seg_ir"}) {
      const std::string p = std::string(seg) + ".proj.";
      add(out, p + "0.weight", {2 * C, 2 * C, 3, 3});
      add(out, p + "0.bias", {2 * C});
      add_bn(out, p + "1", 2 * C);
      add(out, p + "3.weight", {1, 2 * C, 3, 3});
      add(out, p + "3.bias", {1});
    }
  }
  if (c.decoders.layout) {
    add_ehc_transen(out, c, "layout.");
    add(out, "layout.emb_shared_latent.1.1.weight", {kLayoutLatent, c.layout_dim, 3});
    add_bn(out, "layout.emb_shared_latent.2", kLayoutLatent);
    add(out, "layout.modalities.0.pred_bon.weight", {2, kLayoutLatent, 1});
    add(out, "layout.modalities.0.pred_bon.bias", {2}, true);
    add(out, "layout.modalities.0.pred_cor.weight", {1, kLayoutLatent, 1});
    add(out, "layout.modalities.0.pred_cor.bias", {1}, true);
  }
  if (c.decoders.pose) {
    add_ehc_transen(out, c, "pose.");
    add(out, "pose.head.0.weight", {c.pose_hidden, c.layout_dim});
    add(out, "pose.head.0.bias", {c.pose_hidden});
    add(out, "pose.head.2.weight", {2, c.pose_hidden});
    add(out, "pose.head.2.bias", {2});
  }
  return out;
}

std::vector<std::string> ignored_tensors(const ModelConfig& c) {
  std::vector<std::string> r;
  for (const auto& bn : batchnorms(c)) r.push_back(bn + ".num_batches_tracked");
  return r;
}

Decoders detect_decoders(const SafeTensors& st) {
  Decoders d{false, false, false};
  for (const auto& n : st.names()) {
    if (starts_with(n, "seg_bg.") || starts_with(n, "seg_ir.")) d.region = true;
    else if (starts_with(n, "layout.")) d.layout = true;
    else if (starts_with(n, "pose.")) d.pose = true;
  }
  return d;
}

ModelConfig infer_model_config(const SafeTensors& st, std::vector<std::string>* warnings) {
  const std::string file = "safetensors '" + st.path() + "': ";
  ModelConfigJson g;
  const std::string text = st.pagc_config();
  const bool has_config = st.metadata().count("pagc.config") != 0;
  if (has_config) {
    try {
      g = parse_config_json(text, warnings);
    } catch (const Error& e) {
      throw Error(e.kind(), file + e.what());
    }
  }
  ModelConfig c;
  c.decoders = detect_decoders(st);
  const std::vector<std::string> names = st.names();

  // Backbone sizes.
  if (!g.embed_dim)
    if (auto v = dim_of(st, "input_proj.proj.0.weight", 0)) c.embed_dim = *v;
  if (g.embed_dim) c.embed_dim = *g.embed_dim;
  for (int s = 0; s < kStages; ++s) {
    const std::string blocks = std::string(kStageNames[s]) + ".blocks.";
    if (!g.depths)
      if (int n = count_modules(names, blocks); n > 0) c.depths[s] = n;
    if (!g.heads)
      if (auto a = dim_of(st, blocks + "0.dattn.A_proj.weight", 0); a && *a % 9 == 0) c.heads[s] = *a / 9;
  }
  if (!g.mlp_ratio && c.embed_dim > 0)
    if (auto h = dim_of(st, "encoderlayer_0.blocks.0.mlp.linear1.0.weight", 0))
      c.mlp_ratio = static_cast<double>(*h) / c.embed_dim;

  // Decoder sizes: from the layout decoder, else from the pose decoder (same shapes).
  for (const char* p : {"pose.", "layout."}) {  // layout last, so it wins
    const std::string pre = p;
    if ((pre == "layout." && !c.decoders.layout) || (pre == "pose." && !c.decoders.pose)) continue;
    if (auto h = dim_of(st, pre + "horizon_refine.pos", 2); h && *h <= kMaxImgH) c.img_h = 2 * *h;
    if (auto h = dim_of(st, pre + "decoder.ghc_lst.0.7.weight", 2); h && *h <= kMaxImgH) c.img_h = 4 * *h;
    if (auto d = dim_of(st, pre + "decoder.fuse.0.weight", 0)) c.layout_dim = *d;
    if (int n = count_modules(names, pre + "horizon_refine.transen.layers."); n > 0) c.transen.layers = n;
    if (auto f = dim_of(st, pre + "horizon_refine.transen.layers.0.linear1.weight", 0)) c.transen.ffn = *f;
  }
  if (auto p = dim_of(st, "pose.head.0.weight", 0)) c.pose_hidden = *p;
  c = apply(g, c);

  if (warnings) {
    const bool decoders = c.decoders.layout || c.decoders.pose;
    if (!has_config)
      warnings->push_back("no pagc.config in the metadata: sizes inferred from the tensor shapes, input_norm 'imagenet' assumed" +
                          std::string(decoders ? ", transen.heads " + std::to_string(c.transen.heads) + " assumed" : ""));
    else {
      if (!g.input_norm) warnings->push_back("pagc.config has no input_norm: 'imagenet' assumed");
      if (decoders && !g.transen_heads)
        warnings->push_back("pagc.config has no transen.heads: " + std::to_string(c.transen.heads) + " assumed");
    }
  }
  try {
    validate(c);
  } catch (const Error& e) {
    throw Error(ErrorKind::BadFile, file + e.what());
  }
  return c;
}

void check_tensors(const ModelConfig& c, const SafeTensors& st) {
  const std::vector<TensorSpec> expected = expected_tensors(c);
  std::map<std::string, const TensorSpec*> by_name;
  for (const auto& t : expected) by_name[t.name] = &t;
  std::set<std::string> ignored;
  for (auto& n : ignored_tensors(c)) ignored.insert(std::move(n));

  std::vector<std::string> missing, unexpected, wrong_shape, wrong_dtype, nonfinite;
  for (const auto& t : expected) {
    if (!st.has(t.name)) {
      if (!t.optional) missing.push_back(quoted(t.name));
      continue;
    }
    const TensorInfo& info = st.info(t.name);
    if (info.shape != t.shape)
      wrong_shape.push_back(quoted(t.name) + " expected " + shape_string(t.shape) + ", found " + shape_string(info.shape));
  }
  for (const auto& n : st.names())
    if (!by_name.count(n) && !ignored.count(n)) unexpected.push_back(quoted(n));
  std::sort(unexpected.begin(), unexpected.end());

  const std::string file = "safetensors '" + st.path() + "': ";
  if (!missing.empty() || !unexpected.empty() || !wrong_shape.empty()) {
    std::string msg = file + "tensors do not match the model (" + describe(c) + "):";
    if (!st.has("input_proj.proj.0.weight") && !st.has("output_proj.proj.0.weight"))
      msg = file + "not a PanoFormer/PAGCNet checkpoint (no input_proj or output_proj tensors); against " + describe(c) + ":";
    auto part = [&](const std::vector<std::string>& v, const std::string& what) {
      if (v.empty()) return;
      if (msg.back() != ':') msg += ";";
      msg += " " + std::to_string(v.size()) + " " + what + ": " + name_list(v);
    };
    part(missing, "missing");
    part(unexpected, "unexpected");
    part(wrong_shape, "with the wrong shape");
    throw Error(ErrorKind::BadFile, msg);
  }

  for (const auto& t : expected) {
    if (!st.has(t.name)) continue;
    const TensorInfo& info = st.info(t.name);
    if (!dtype_is_float_weight(info.dtype)) wrong_dtype.push_back(quoted(t.name) + " is " + dtype_name(info.dtype));
  }
  if (!wrong_dtype.empty())
    throw Error(ErrorKind::Unsupported, file + std::to_string(wrong_dtype.size()) +
                                            " weight(s) with a dtype the engine cannot use (expected F32, F16 or BF16): " +
                                            name_list(wrong_dtype));

  for (const auto& t : expected) {
    if (!st.has(t.name)) continue;
    std::uint64_t first = 0;
    if (const std::uint64_t n = st.count_nonfinite(t.name, &first))
      nonfinite.push_back(quoted(t.name) + " has " + std::to_string(n) + " (first at flat index " + std::to_string(first) + ")");
  }
  if (!nonfinite.empty())
    throw Error(ErrorKind::BadFile, file + "weights must be finite, but " + std::to_string(nonfinite.size()) +
                                        " tensor(s) hold NaN or Inf: " + name_list(nonfinite));
}

ModelConfig load_model_config(const SafeTensors& st, std::vector<std::string>* warnings) {
  ModelConfig c = infer_model_config(st, warnings);
  check_tensors(c, st);
  return c;
}

std::string describe(const ModelConfig& c) {
  std::string s = "PAGCNet input ";
  if (c.fixed_input_size())
    s += std::to_string(c.img_h) + "x" + std::to_string(2LL * c.img_h);
  else
    s += "any Hx2H, H a multiple of 32 (default " + std::to_string(c.img_h) + ")";
  s += ", embed_dim " + std::to_string(c.embed_dim) + ", depths " + int_list(c.depths) + ", heads " + int_list(c.heads) +
       ", mlp_ratio " + fmt_double(c.mlp_ratio) + ", input_norm " + input_norm_name(c.input_norm);
  if (c.decoders.layout || c.decoders.pose)
    s += ", layout_dim " + std::to_string(c.layout_dim) + ", transen " + std::to_string(c.transen.layers) + "x" +
         std::to_string(c.transen.heads) + " heads ffn " + std::to_string(c.transen.ffn);
  if (c.decoders.pose) s += ", pose_hidden " + std::to_string(c.pose_hidden);
  s += "; decoders: " + decoder_list(c.decoders);
  if (!c.decoders.region && !c.decoders.layout && !c.decoders.pose) s += " only (backbone-only checkpoint)";
  return s;
}

}  // namespace pagc
