#pragma once
// The simulated camera of a synthetic sample (docs/SYNTH.md, "Camera model"): what a phone or
// consumer 360 camera does to the scene's light before rgb.png exists. The parameters are drawn
// per sample from their own SplitMix64 stream (seeded from the sample seed and a tag no room stage
// uses), so switching the camera on or off leaves every room draw unchanged. Every parameter is
// drawn on every sample, in a fixed order, whether or not its effect is then used, so that one
// effect's options never shift the draws of another.
//
// Angles are in degrees of the panorama, not pixels, so that one seed gives the same camera at
// every resolution; the pipeline converts them to pixels (CameraApplied records the result).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pagc::synth {

enum class CameraMode { None, Phone };
const char* to_string(CameraMode m);
// "none" or "phone"; false for anything else.
bool parse_camera_mode(const std::string& text, CameraMode* mode);

// The library's default is None (the renderer's own image), like RoomGeneratorOptions' plain
// style: callers that measure other things keep their inputs. pagc-synth defaults to phone.
struct CameraOptions {
  CameraMode mode = CameraMode::None;
};

// What covers the nadir, where the tripod stood.
enum class TripodPatchKind { None, Smear, Disc, Logo };
const char* to_string(TripodPatchKind k);

// One lens of the stitched rig. Its sector of the panorama is the longitudes
// [first_seam + k·360/N, first_seam + (k+1)·360/N); its axis points at the sector's centre on the
// horizon.
struct LensParams {
  double vignetting = 0.0;                  // v: gain 1 − v·(1 − cos α), α = angle from the axis
  double exposure = 1.0;                    // this sensor's exposure relative to the rig's
  std::array<double, 3> colour = {1, 1, 1};  // this sensor's RGB response relative to the rig's
};

struct CameraModel {
  uint64_t seed = 0;  // hashes the per-pixel noise and the logo pattern

  // Auto-exposure: the cos φ-weighted geometric mean luminance is brought to
  // exposure_target · 2^exposure_bias_ev (the bias makes some images dark, some bright).
  double exposure_target = 0.3, exposure_bias_ev = 0.0;

  // White balance error: cast > 0 cool (daylight-blue), < 0 warm (tungsten-orange), tint > 0
  // green, < 0 magenta. Gains normalised to keep the luminance.
  double wb_cast = 0.0, wb_tint = 0.0;
  std::array<double, 3> wb_gain = {1, 1, 1};

  // Stitching
  int lenses = 2;
  double first_seam_deg = 0.0;         // longitude of the seam between the last lens and lens 0
  double seam_blend_deg = 1.0;         // half-width of the linear cross-fade at each seam
  std::vector<LensParams> lens;        // size lenses
  int shifted_lens = -1;               // a misaligned lens (its image moved), −1: none
  double shift_x_deg = 0.0, shift_y_deg = 0.0;

  // Optics: Gaussian blur of σ degrees on the sphere (wider in x near the poles, where the
  // equirectangular grid is stretched).
  double blur_sigma_deg = 0.0;

  // Sensor noise in linear units after exposure: variance = shot·x + read², a fraction
  // `chroma` of it independent per channel (the rest shared: luminance noise).
  double noise_shot = 0.0, noise_read = 0.0, noise_chroma = 0.0;

  // Tone: linear x ≥ white_point clips to 255; below it an extended-Reinhard shoulder, the sRGB
  // encoding, then an S-curve of strength `contrast`.
  double white_point = 2.0, contrast = 0.0;

  // Nadir: the bottom `tripod_fraction` of the rows (a disc around φ = +90°).
  TripodPatchKind tripod = TripodPatchKind::None;
  double tripod_fraction = 0.0;
  std::array<double, 3> tripod_colour = {0, 0, 0}, tripod_accent = {1, 1, 1};  // display [0, 1]

  int jpeg_quality = 90;
};

// The parameters of sample `seed`'s camera (CameraMode::Phone).
CameraModel draw_camera_model(uint64_t seed);

// The resolution-dependent values the pipeline derived when it ran on one image.
struct CameraApplied {
  double metered_luminance = 0.0;  // before exposure
  double exposure_gain = 1.0;
  int shift_x_px = 0, shift_y_px = 0;
  double seam_blend_px = 0.0;
  double blur_sigma_px = 0.0;
  int tripod_first_row = -1;  // rows ≥ this are covered; −1 none
};

// meta.json's "camera" object.
nlohmann::ordered_json camera_json(const CameraModel& model, const CameraApplied& applied);

}  // namespace pagc::synth
