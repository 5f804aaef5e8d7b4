#include "api/photo_alignment.h"

#include "base/error.h"

#include "panorama/align/alignment_json.h"
#include "panorama/align/pano_rotation.h"
#include "panorama/align/panorama_alignment.h"
#include "panorama/align/photo_layout.h"
#include "base/atomic_file.h"
#include "panorama/output/layout_json.h"
#include "panorama/output/png_file.h"

namespace pagc {

std::optional<InferAlignment> align_for_infer(const std::string& mode, const std::string& image_path,
                                              const RgbImage& canvas, int valid_row_begin, int valid_row_end) {
  if (mode.empty()) return std::nullopt;
  InferAlignment ia;
  const std::vector<uint8_t> bytes = align::read_file_bytes(image_path);
  align::VanishingOptions vo;
  vo.valid_row_begin = valid_row_begin;
  vo.valid_row_end = valid_row_end;
  ia.alignment = align::estimate_alignment(canvas, bytes, align::parse_align_source(mode), &ia.warnings, vo);
  ia.upright = align::rotate_panorama(canvas, ia.alignment.rotation);
  return ia;
}

void write_aligned_layout_files(const std::string& json_path, const std::string& png_path,
                                const output::LayoutColumns& cols, const geometry::LayoutDecodeResult& dec,
                                std::optional<double> h, const RgbImage& photo, const align::Alignment& a) {
  const geometry::CornerLayout* corners = dec.valid ? &dec.corners : nullptr;
  nlohmann::ordered_json j = output::make_layout_json(cols, &dec, h);
  const align::PhotoLayout grid = align::map_layout_to_photo(cols, corners, a.rotation, 2 * cols.height, cols.height);
  j["photo_frame"] = align::photo_layout_json(grid, a);
  std::string text;
  try {
    text = j.dump(1) + "\n";
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::InvalidArgument, "layout JSON '" + json_path + "': cannot encode: " + e.what());
  }
  write_file_atomic(json_path, text);
  const align::PhotoLayout on_photo = align::map_layout_to_photo(cols, corners, a.rotation, photo.width, photo.height);
  output::write_png(png_path, output::bgr_mat_from_rgb(align::draw_photo_layout_overlay(photo, on_photo), "overlay",
                                                       png_path));
}

void write_summary_with_alignment(const std::string& path, const output::InferenceSummary& s, const Result& r,
                                  const align::Alignment& a) {
  nlohmann::ordered_json j = output::make_summary_json(s, &r);
  nlohmann::ordered_json g = align::alignment_json(a);
  g["frames"] =
      "depth maps, masks, weight, .npy, point cloud, depth mesh and layout.png in the photo's frame; layout.json's "
      "top level, camera height, room numbers and room.obj (textured by .upright.png) in the upright (gravity) frame";
  j["alignment"] = g;
  std::string text;
  try {
    text = j.dump(2) + "\n";
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::InvalidArgument, "summary JSON '" + path + "': cannot encode: " + e.what());
  }
  write_file_atomic(path, text);
}

}  // namespace pagc
