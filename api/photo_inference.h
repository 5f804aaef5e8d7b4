#pragma once
// One photo through the whole product, as `pagc infer` runs it: decode → --vfov band on its 2:1
// canvas (panorama/resample/partial_panorama.h) → --align levelling (api/photo_alignment.h) →
// resize → Model::run → maps back into the photo's frame → --output-size upsampling
// (api/result_resample.h) → metric scale from a known camera height (api/metric_scale.h) → the
// room's numbers. The files are written from the result by api/output_files.h.
//
//   pagc::PhotoInference p = pagc::infer_photo(model, "room.jpg", {});
//   pagc::write_inference_files(p, model, {"out", "room"});   // the files `pagc infer` writes
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "api/pagc.h"
#include "api/photo_alignment.h"
#include "panorama/geometry/room_measurements.h"
#include "panorama/resample/partial_panorama.h"

namespace pagc {

struct PhotoOptions {
  bool force_resize = false;   // accept a photo that is not 2:1 (stretched to the input)
  std::string align;           // "" off, else auto | xmp | lines (photo_alignment.h)
  bool original_size = true;   // per-pixel results at the photo's size, else the model's
  double vfov = 0.0;           // > 0: a partial panorama covering DEG of latitude
  double camera_height = 0.0;  // > 0: known camera height, metres (metric scale)
  // Per-pixel results at the photo's size cost host memory per photo pixel (the seven float maps,
  // the photo, the writers' buffers: about 55 bytes each, docs/PERFORMANCE.md); a larger photo is
  // refused before any of it is allocated. 0: no limit.
  int64_t max_output_pixels = kDefaultMaxOutputPixels;
  static constexpr int64_t kDefaultMaxOutputPixels = int64_t(8192) * 4096;
};

struct PhotoInference {
  std::string image_path;
  PhotoOptions options;
  int image_width = 0, image_height = 0;  // as decoded
  int input_width = 0, input_height = 0;  // the network's grid
  Result result;     // in the photo's frame, on the output grid, in output units (after scaling)
  RgbImage canvas;   // the photo (a --vfov one on its padded 2:1 canvas)
  RgbImage sized;    // the canvas at the network's size
  std::optional<resample::PanoramaBand> band;  // --vfov
  std::optional<InferAlignment> aligned;       // --align
  bool upsampled = false;  // the maps were brought from the model's grid to the photo's
  HeightEstimates estimates;  // the network's own, before any --camera-height rescaling
  double scale_factor = 1.0;  // known / estimated camera height; 1 without --camera-height
  std::optional<geometry::FloorPlan> room_plan;  // metric, from the decoded polygon
  std::optional<geometry::RoomMeasurements> room;
  std::chrono::steady_clock::time_point started;  // before decoding (summary's total)
  double decode_ms = 0, align_ms = 0, upsample_ms = 0;
};

// Throws Error: BadFile/InvalidArgument for a photo that cannot be used (unreadable, wrong
// aspect, a --vfov it does not fit, more pixels than max_output_pixels at the photo's size, an
// undefined estimate with --camera-height); device errors as Model::run.
PhotoInference infer_photo(Model& model, const std::string& image_path, const PhotoOptions& options);

}  // namespace pagc
