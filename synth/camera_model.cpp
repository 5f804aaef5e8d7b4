#include "synth/camera_model.h"

#include <algorithm>
#include <cmath>

#include "synth/synth_rng.h"

namespace pagc::synth {
namespace {

// The camera's stream tag: far from the room generator's small tags (1, 2, ...) so that a room
// stage added later cannot take the same stream.
constexpr uint64_t kCameraStreamTag = 0x43414D4552413031ULL;  // "CAMERA01"
constexpr int kMaxLenses = 6;

SplitMix64 camera_stream(uint64_t seed) { return SplitMix64(mix64(seed ^ (0xA0761D6478BD642FULL * kCameraStreamTag))); }

}  // namespace

const char* to_string(CameraMode m) { return m == CameraMode::None ? "none" : "phone"; }

bool parse_camera_mode(const std::string& text, CameraMode* mode) {
  if (text == "none") *mode = CameraMode::None;
  else if (text == "phone") *mode = CameraMode::Phone;
  else return false;
  return true;
}

const char* to_string(TripodPatchKind k) {
  switch (k) {
    case TripodPatchKind::None: return "none";
    case TripodPatchKind::Smear: return "smear";
    case TripodPatchKind::Disc: return "disc";
    case TripodPatchKind::Logo: return "logo";
  }
  return "?";
}

CameraModel draw_camera_model(uint64_t seed) {
  SplitMix64 r = camera_stream(seed);
  CameraModel m;
  m.seed = seed;

  m.exposure_target = r.uniform(0.20, 0.34);
  m.exposure_bias_ev = r.uniform(-1.25, 1.25);

  m.wb_cast = r.uniform(-1.0, 0.6);  // indoor photos lean warm (tungsten, warm LEDs)
  m.wb_tint = r.uniform(-0.3, 0.3);
  const double gr = std::exp(-0.25 * m.wb_cast), gg = std::exp(0.06 * m.wb_tint), gb = std::exp(0.30 * m.wb_cast);
  const double luminance = 0.2126 * gr + 0.7152 * gg + 0.0722 * gb;
  m.wb_gain = {gr / luminance, gg / luminance, gb / luminance};

  static const int kLensCounts[] = {2, 3, 4, 5, 6};
  m.lenses = kLensCounts[r.pick({0.45, 0.1, 0.2, 0.05, 0.2})];
  m.first_seam_deg = r.uniform(-180.0, 180.0);
  m.seam_blend_deg = r.uniform(0.3, 2.0);
  const double vignetting = r.uniform(0.05, 0.35);  // what is left after in-camera lens-shading correction
  const double exposure_spread = r.uniform(0.01, 0.08), colour_spread = r.uniform(0.003, 0.025);
  for (int k = 0; k < kMaxLenses; ++k) {  // all six drawn: the lens count does not move later draws
    LensParams p;
    p.vignetting = vignetting * r.uniform(0.85, 1.15);
    p.exposure = 1.0 + r.uniform(-exposure_spread, exposure_spread);
    p.colour[0] = 1.0 + r.uniform(-colour_spread, colour_spread);
    p.colour[2] = 1.0 + r.uniform(-colour_spread, colour_spread);
    if (k < m.lenses) m.lens.push_back(p);
  }
  const bool misaligned = r.chance(0.4);
  const int shifted = r.uniform_int(0, m.lenses - 1);
  double sx = r.uniform(0.15, 0.9);  // magnitude, then sign: see draw order in synth_rng.h
  if (!r.chance(0.5)) sx = -sx;
  const double sy = r.uniform(-0.5, 0.5);
  if (misaligned) {
    m.shifted_lens = shifted;
    m.shift_x_deg = sx;
    m.shift_y_deg = sy;
  }

  m.blur_sigma_deg = r.uniform(0.05, 0.35);

  // ISO-like gain, log-uniform over 5 stops: shot and read noise grow with it. Sized to a phone's
  // output after its own denoising: at mid grey (0.18) σ is 0.0023 (base ISO) to 0.013 (×32) in
  // linear light, about 0.5 to 4 8-bit levels after the tone curve.
  const double iso = std::exp2(r.uniform(0.0, 5.0));
  m.noise_shot = 3e-5 * iso;
  m.noise_read = 4e-4 * std::pow(iso, 0.6);
  const bool chroma = r.chance(0.6);
  const double chroma_fraction = r.uniform(0.2, 0.8);
  m.noise_chroma = chroma ? chroma_fraction : 0.0;

  m.white_point = r.uniform(1.0, 2.2);
  m.contrast = r.uniform(0.1, 0.6);

  static const TripodPatchKind kPatches[] = {TripodPatchKind::None, TripodPatchKind::Smear, TripodPatchKind::Disc,
                                             TripodPatchKind::Logo};
  m.tripod = kPatches[r.pick({0.1, 0.35, 0.3, 0.25})];
  m.tripod_fraction = r.uniform(0.05, 0.12);
  const double grey = r.uniform(0.0, 0.4);
  for (double& c : m.tripod_colour) c = std::clamp(grey + r.uniform(-0.03, 0.03), 0.0, 1.0);
  for (double& c : m.tripod_accent) c = r.uniform(0.5, 1.0);

  m.jpeg_quality = r.uniform_int(55, 95);
  return m;
}

nlohmann::ordered_json camera_json(const CameraModel& m, const CameraApplied& a) {
  using ojson = nlohmann::ordered_json;
  auto rgb = [](const std::array<double, 3>& v) { return ojson::array({v[0], v[1], v[2]}); };
  ojson lenses = ojson::array();
  for (const LensParams& p : m.lens)
    lenses.push_back({{"vignetting", p.vignetting}, {"exposure", p.exposure}, {"colour", rgb(p.colour)}});
  ojson j;
  j["model"] = "phone";
  j["exposure"] = {{"target", m.exposure_target},
                   {"bias_ev", m.exposure_bias_ev},
                   {"metered_luminance", a.metered_luminance},
                   {"gain", a.exposure_gain}};
  j["white_balance"] = {{"cast", m.wb_cast}, {"tint", m.wb_tint}, {"gain", rgb(m.wb_gain)}};
  ojson shift = nullptr;
  if (m.shifted_lens >= 0)
    shift = {{"lens", m.shifted_lens},
             {"x_deg", m.shift_x_deg},
             {"y_deg", m.shift_y_deg},
             {"x_px", a.shift_x_px},
             {"y_px", a.shift_y_px}};
  j["stitching"] = {{"lenses", m.lenses},
                    {"first_seam_deg", m.first_seam_deg},
                    {"seam_blend_deg", m.seam_blend_deg},
                    {"seam_blend_px", a.seam_blend_px},
                    {"lens", lenses},
                    {"misalignment", shift}};
  j["blur"] = {{"sigma_deg", m.blur_sigma_deg}, {"sigma_px", a.blur_sigma_px}};
  j["noise"] = {{"shot", m.noise_shot}, {"read", m.noise_read}, {"chroma", m.noise_chroma}};
  j["tone"] = {{"white_point", m.white_point}, {"contrast", m.contrast}};
  j["tripod"] = {{"kind", to_string(m.tripod)},
                 {"fraction", m.tripod_fraction},
                 {"first_row", a.tripod_first_row},
                 {"colour", rgb(m.tripod_colour)},
                 {"accent", rgb(m.tripod_accent)}};
  j["jpeg_quality"] = m.jpeg_quality;
  return j;
}

}  // namespace pagc::synth
