#pragma once
// The PAGCNet configuration (docs/spec/PAGCNET.md §2): sizes from the `pagc.config` metadata JSON,
// missing fields inferred from the tensor shapes, the decoders present from the keys, and the
// complete list of tensors such a model has, used to check a weights file in one pass.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "network/weights/safetensors.h"

namespace pagc {

enum class InputNorm { ImageNet, None };
const char* input_norm_name(InputNorm n);  // "imagenet" | "none"

struct TransEnConfig {
  int layers = 1;
  int heads = 8;
  int ffn = 2048;
};

// Heads beyond the backbone. Depth (PanoFormer's output_proj) is part of the backbone and always
// runs. Not part of pagc.config: a checkpoint has a decoder when it has any key with its prefix
// (region: `seg_bg.` / `seg_ir.`, layout: `layout.`, pose: `pose.`).
struct Decoders {
  bool region = true;
  bool layout = true;
  bool pose = true;
};

constexpr int kStages = 9;
// State-dict prefixes of the nine PanoFormer stages, in config order (depths[i], heads[i]).
extern const std::array<const char*, kStages> kStageNames;
// Stage widths as multiples of embed_dim.
constexpr std::array<int, kStages> kStageWidth = {1, 2, 4, 8, 16, 16, 8, 4, 2};
constexpr int kLayoutLatent = 256;  // HoHoNet Upsample1D output channels (fixed)

struct ModelConfig {
  int img_h = 512;
  int embed_dim = 32;
  std::array<int, kStages> depths = {2, 2, 2, 2, 2, 2, 2, 2, 2};
  std::array<int, kStages> heads = {1, 2, 4, 8, 16, 16, 8, 4, 2};
  double mlp_ratio = 4.0;
  InputNorm input_norm = InputNorm::ImageNet;
  int layout_dim = 1024;
  TransEnConfig transen;
  int pose_hidden = 256;
  Decoders decoders;

  int stage_channels(int stage) const { return embed_dim * kStageWidth[stage]; }
  // LeFF hidden width, int(C·mlp_ratio) as PanoFormer computes it.
  int mlp_hidden(int stage) const;
  // The layout and pose decoders fix the input height (EHC kernels, TransEn table).
  bool fixed_input_size() const { return decoders.layout || decoders.pose; }
};

// Limits that keep every derived size far from overflow and the expected list small.
constexpr int kMaxImgH = 16384;
constexpr int kMaxEmbedDim = 4096;
constexpr int kMaxBlocks = 64;
constexpr int kMaxWidth = 1 << 20;

// Fields present in a pagc.config JSON; absent ones are empty.
struct ModelConfigJson {
  std::optional<int> img_h, embed_dim;
  std::optional<std::array<int, kStages>> depths, heads;
  std::optional<double> mlp_ratio;
  std::optional<InputNorm> input_norm;
  std::optional<int> layout_dim;
  std::optional<int> transen_layers, transen_heads, transen_ffn;
  std::optional<int> pose_hidden;
};

// Parses the JSON text. Unknown fields are appended to *warnings ("pagc.config: unknown field
// 'x' ignored"); invalid JSON, a non-object, or a field of the wrong type throws
// Error(BadFile) naming the field ("pagc.config: 'depths' must be an array of 9 integers").
ModelConfigJson parse_config_json(const std::string& text, std::vector<std::string>* warnings = nullptr);
// Defaults overridden by the fields given (decoders left all present).
ModelConfig parse_model_config(const std::string& text, std::vector<std::string>* warnings = nullptr);
// The pagc.config JSON of a config (decoders are not part of it).
std::string to_json(const ModelConfig& c);

// Throws Error(InvalidArgument) naming the first offending field and what it must satisfy.
void validate(const ModelConfig& c);
// Throws Error(InvalidArgument) unless h×w can run: h a positive multiple of 32, w = 2h, and
// h = img_h when a layout or pose decoder is present.
void validate_input_size(const ModelConfig& c, int h, int w);

struct TensorSpec {
  std::string name;
  Shape shape;
  bool optional = false;  // may be absent (TransEn `pos`, LayoutEstimator biases)
};
// Every tensor a model with this config has, backbone in official state-dict order, then the
// decoders present (region, layout, pose). The config must be valid.
std::vector<TensorSpec> expected_tensors(const ModelConfig& c);
// BatchNorm `num_batches_tracked` counters: accepted, never read.
std::vector<std::string> ignored_tensors(const ModelConfig& c);

Decoders detect_decoders(const SafeTensors& st);

// pagc.config (if any) + shape inference + decoders from the keys, validated. Notes for the
// user (unknown fields, assumed values) go to *warnings. Throws Error(BadFile) naming the file.
ModelConfig infer_model_config(const SafeTensors& st, std::vector<std::string>* warnings = nullptr);
// Checks that the file holds exactly expected_tensors(c) (optional ones may be absent,
// ignored_tensors(c) are allowed) with the expected shapes, float dtypes and finite values.
// Throws one Error per kind of problem, each naming every offending tensor:
// BadFile for missing / unexpected / wrong-shape and for NaN/Inf, Unsupported for dtypes.
void check_tensors(const ModelConfig& c, const SafeTensors& st);
// infer_model_config + check_tensors: what the engine calls before reading any weight.
ModelConfig load_model_config(const SafeTensors& st, std::vector<std::string>* warnings = nullptr);

// One line for logs: "PAGCNet 512x1024, embed 32, depths [2,...], decoders: depth, region, ...".
std::string describe(const ModelConfig& c);

}  // namespace pagc
