#pragma once
// The files of `pagc infer`, written from a PhotoInference (api/photo_inference.h). One table
// (output_files.cpp) lists every file: its suffix, its kind (the key in summary.json "outputs"),
// when it applies, its writer and its one-line description (output_file_list: the CLI's help
// prints it, so the list is written once). Files per image are named <stem><suffix> in the output
// directory: the fused and network depth (PNG, npy), a preview, point cloud, meshes, the layout's
// room, layout JSON and overlay, masks, fusion weight, with save_raw every per-pixel fusion input,
// and summary.json.
// Every file is written atomically (base/atomic_file.h). Per-pixel files are on the
// result's grid; the 3D files need the whole sphere, so a band result goes back onto its canvas
// with NaN padding.
#include <string>
#include <utility>
#include <vector>

#include "api/photo_inference.h"
#include "panorama/output/summary_json.h"

namespace pagc {

struct OutputPlan {
  std::string directory = ".";
  std::string stem = "image";  // file names: <stem><suffix>
  bool save_raw = false;       // also the float32 fusion inputs
  int ply_stride = 0;          // 0: ceil(grid width / 1024)
  int mesh_stride = 0;         // 0: max(2, ceil(grid width / 512))
  double mask_zenith = 0.0, mask_nadir = 0.0;  // degrees around the poles left out of the 3D files
  double preview_max = 0.0;    // > 0: preview colour range [0, M] metres; else 2-98 % percentiles
};

// (kind, path) in the order written: the summary's "outputs".
using OutputFiles = std::vector<std::pair<std::string, std::string>>;

// Writes every file of the table that applies, except summary.json; `warnings` gains a line for a
// file left out (e.g. a room polygon that cannot be triangulated). Throws Error(BadFile) when a
// file cannot be written.
// One line per file of the table (suffix, companion, description), for help texts.
std::string output_file_list();

OutputFiles write_outputs(const PhotoInference& p, const OutputPlan& plan, std::vector<std::string>& warnings);

// The summary of one inference (summary.json) without outputs and timings of the writing.
output::InferenceSummary make_inference_summary(const PhotoInference& p, const Model& model);

// write_outputs, then summary.json (with every file, the write time and the total time since
// p.started). Returns the summary as written; its outputs do not list summary.json itself.
output::InferenceSummary write_inference_files(const PhotoInference& p, const Model& model, const OutputPlan& plan);

}  // namespace pagc
