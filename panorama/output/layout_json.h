#pragma once
// The layout of one panorama as JSON. The top level is a superset of HorizonNet's inference
// output, so its viewers read it unchanged:
//   "z0", "z1", "uv"     HorizonNet (geometry::to_uv_json via LayoutDecodeResult::uv_json(): corner
//                        k's ceiling point then floor point, [x/W, y/H] in index coordinates);
//                        present only when a decoded layout is given and it is valid
//   "format"             "pagc-layout/1"
//   "width", "height"    the grid the columns and rows refer to
//   "conventions"        one line restating docs/spec/GEOMETRY.md §1.1
//   "columns"            "phi_ceil_rad", "phi_floor_rad" (W each, the network's values as given,
//                        not clamped), "ceil_row", "floor_row" (y = H(φ/π + ½) − ½, continuous
//                        rows, pixel i's centre at i, §2.1), "corner_prob" (σ of the corner logit;
//                        only when the logits are given)
//   "decode"             when a decoded layout is given: "valid", "cuboid", "note", "z0", "z1",
//                        "kappa" (h_u/h_c), "peaks" (columns), "corners" ([x, y_ceil, y_floor]
//                        rows in HorizonNet order), "floor_plan_unit" ([x_c, z_c] in units of h_c)
//   "camera_height_m", "floor_plan_m"   when a camera height is given and the layout is valid
// Real numbers are written as the shortest decimal that reads back as the same float32 (the
// network's precision); derived rows go through float32 too. Non-finite values are null.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "panorama/geometry/layout_decode.h"
#include "panorama/output/layout_columns.h"

namespace pagc::output {

nlohmann::ordered_json make_layout_json(const LayoutColumns& columns,
                                        const geometry::LayoutDecodeResult* decoded = nullptr,
                                        std::optional<double> camera_height_m = std::nullopt);
// Atomic (atomic_file.h), indented by 1 space per level.
void write_layout_json(const std::string& path, const LayoutColumns& columns,
                       const geometry::LayoutDecodeResult* decoded = nullptr,
                       std::optional<double> camera_height_m = std::nullopt);

}  // namespace pagc::output
