#pragma once
// Levelling a photo for the network (`pagc infer --align`, docs/ALIGN.md). The order in
// infer_photo (api/photo_inference.h): --vfov canvas → level it (here) → resize → run → maps back
// into the photo's frame (api/result_to_photo.h) → --output-size upsampling → --vfov padding
// invalid. The layout, the camera height, room numbers and room.obj stay in the upright (gravity)
// frame; layout.json gains a "photo_frame" group and the overlay shows the layout mapped onto the
// photo.
#include <optional>
#include <string>
#include <vector>

#include "panorama/align/gravity_rotation.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/image_input.h"
#include "panorama/output/layout_columns.h"
#include "panorama/output/summary_json.h"
#include "panorama/result.h"

namespace pagc {

struct InferAlignment {
  align::Alignment alignment;
  RgbImage upright;                   // the canvas levelled (the network's input before resizing)
  std::vector<std::string> warnings;  // no lines / no XMP / corrupt XMP: the image is used as it is
};

// mode: "" (no --align) → nullopt; else auto|xmp|lines. valid rows: the photo's rows on a --vfov
// canvas (0, 0: all). A file that cannot be read again throws Error(BadFile).
std::optional<InferAlignment> align_for_infer(const std::string& mode, const std::string& image_path,
                                              const RgbImage& canvas, int valid_row_begin = 0,
                                              int valid_row_end = 0);

// layout.json with "photo_frame" (the layout mapped into a photo grid of layout_width × the
// columns' height) and the overlay of the layout mapped onto `photo`; both atomic.
void write_aligned_layout_files(const std::string& json_path, const std::string& png_path,
                                const output::LayoutColumns& columns, const geometry::LayoutDecodeResult& decoded,
                                std::optional<double> camera_height_m, const RgbImage& photo,
                                const align::Alignment& alignment);

// summary.json with the "alignment" group and the frame note; atomic.
void write_summary_with_alignment(const std::string& path, const output::InferenceSummary& s, const Result& result,
                                  const align::Alignment& alignment);

}  // namespace pagc
