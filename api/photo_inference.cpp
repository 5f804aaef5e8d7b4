#include "api/photo_inference.h"

#include "api/metric_scale.h"
#include "api/result_resample.h"
#include "api/result_to_photo.h"
#include "base/elapsed.h"
#include "panorama/result_layout.h"

namespace pagc {
namespace {

using Clock = SteadyClock;

// The model-size maps onto the photo's own pixels, or a partial panorama's padding marked invalid
// at the model's size (at the photo's size there is none).
// `image`: the decoded photo (a --vfov band without its canvas).
void place_on_output_grid(PhotoInference& p, const RgbImage& image) {
  Result& r = p.result;
  const bool photo_grid = p.options.original_size;
  p.upsampled = photo_grid && (p.band || p.image_width != p.input_width || p.image_height != p.input_height);
  if (!p.upsampled) {
    if (!photo_grid && p.band) invalidate_outside_band(r, *p.band);
    return;
  }
  r = p.band ? upsample_result_to_band(r, image, *p.band) : upsample_result(r, image);
}

}  // namespace

PhotoInference infer_photo(Model& model, const std::string& image_path, const PhotoOptions& options) {
  PhotoInference p;
  p.started = Clock::now();
  p.image_path = image_path;
  p.options = options;
  ImageLoadOptions lo;
  lo.force_resize = options.force_resize || options.vfov > 0.0;
  RgbImage image = load_panorama(image_path, lo);
  p.decode_ms = ms_since(p.started);
  p.image_width = image.width;
  p.image_height = image.height;
  const int64_t pixels = int64_t(image.width) * image.height;
  if (options.original_size && options.max_output_pixels > 0 && pixels > options.max_output_pixels)
    throw Error(ErrorKind::InvalidArgument,
                "image '" + image_path + "' is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                    " (" + std::to_string(pixels) + " pixels): per-pixel results at its size would take more than " +
                    "the output limit of " + std::to_string(options.max_output_pixels) +
                    " pixels allows (--max-output-pixels, about 55 bytes of host memory each); use --output-size "
                    "model, or raise the limit");
  if (options.vfov > 0.0) p.band = resample::plan_panorama_band(image.width, image.height, options.vfov);
  // Without a band the photo is its own canvas: moved, not copied (host memory for large photos).
  if (p.band) p.canvas = resample::place_on_canvas(image, *p.band);
  else p.canvas = std::move(image);

  const auto ta = Clock::now();
  p.aligned = align_for_infer(options.align, image_path, p.canvas, p.band ? p.band->top : 0,
                              p.band ? p.band->top + p.band->rows : 0);
  p.align_ms = ms_since(ta);
  p.input_height = model.input_height();
  p.input_width = model.input_width();
  const int H = p.input_height, W = p.input_width;
  p.sized = (p.canvas.width == W && p.canvas.height == H) ? p.canvas : resize_rgb(p.canvas, W, H);
  p.result = model.run(p.aligned ? resize_rgb(p.aligned->upright, W, H) : p.sized);
  if (p.aligned) align::rotate_result_maps_to_photo(p.result, p.aligned->alignment.rotation);

  const auto tu = Clock::now();
  place_on_output_grid(p, p.band ? image : p.canvas);
  p.upsample_ms = ms_since(tu);

  Result& r = p.result;
  p.estimates = height_estimates(r);
  if (options.camera_height > 0.0) {
    p.scale_factor = metric_scale_factor(r.camera_height, options.camera_height);  // refuses an undefined h_c
    apply_metric_scale(r, p.scale_factor);
  }
  // Room numbers in output units (after the metric scale), from the decoded polygon.
  if (r.layout && r.layout->decoded.valid && std::isfinite(r.camera_height) && r.camera_height > 0 &&
      std::isfinite(r.ceiling_distance) && r.ceiling_distance > 0) {
    p.room_plan = to_geometry(r.layout->decoded).metric_plan(r.camera_height);
    p.room = geometry::measure_room(*p.room_plan, r.camera_height, r.ceiling_distance);
  }
  return p;
}

}  // namespace pagc
