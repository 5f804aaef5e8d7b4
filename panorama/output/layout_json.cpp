#include "panorama/output/layout_json.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "base/atomic_file.h"

namespace pagc::output {

namespace {

using ojson = nlohmann::ordered_json;

// The double nearest to the shortest decimal of f, so that the JSON shows that short decimal.
ojson short_float(double v) {
  const float f = static_cast<float>(v);
  if (!std::isfinite(f)) return nullptr;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, f);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

ojson float_array(const std::vector<float>& v) {
  ojson a = ojson::array();
  for (float f : v) a.push_back(short_float(f));
  return a;
}

ojson rows_of(const std::vector<float>& phi, int height) {
  ojson a = ojson::array();
  for (float f : phi) a.push_back(short_float(geometry::boundary_row(f, height)));
  return a;
}

ojson plan_json(const geometry::FloorPlan& plan) {
  ojson a = ojson::array();
  for (const auto& v : plan) a.push_back({short_float(v.x()), short_float(v.y())});
  return a;
}

ojson make(const LayoutColumns& c, const geometry::LayoutDecodeResult* d, std::optional<double> h_c,
           const std::string& path) {
  require_layout_columns(c, "layout JSON", path);
  ojson j;
  if (d && d->valid) {
    const nlohmann::json uv = d->uv_json();  // HorizonNet's fields, reused as they are
    j["z0"] = uv.at("z0").get<double>();
    j["z1"] = uv.at("z1").get<double>();
    j["uv"] = ojson::parse(uv.at("uv").dump());
  }
  j["format"] = "pagc-layout/1";
  j["width"] = c.width();
  j["height"] = c.height;
  j["conventions"] =
      "docs/spec/GEOMETRY.md 1.1: theta(x) = 2pi(x+0.5)/W - pi, phi(y) = pi(y+0.5)/H - pi/2 (positive down); "
      "row y = H(phi/pi + 0.5) - 0.5";
  ojson cols;
  cols["phi_ceil_rad"] = float_array(c.phi_ceil);
  cols["phi_floor_rad"] = float_array(c.phi_floor);
  cols["ceil_row"] = rows_of(c.phi_ceil, c.height);
  cols["floor_row"] = rows_of(c.phi_floor, c.height);
  if (!c.corner_logit.empty()) {
    ojson p = ojson::array();
    for (float z : c.corner_logit) p.push_back(std::isnan(z) ? ojson(nullptr) : short_float(geometry::sigmoid(z)));
    cols["corner_prob"] = p;
  }
  j["columns"] = cols;
  if (d) {
    ojson dj;
    dj["valid"] = d->valid;
    dj["cuboid"] = d->cuboid;
    dj["note"] = d->note;
    dj["z0"] = d->ratio.z0;
    dj["z1"] = std::isfinite(d->ratio.z1) ? ojson(d->ratio.z1) : ojson(nullptr);
    dj["kappa"] = std::isfinite(d->ratio.kappa) ? ojson(d->ratio.kappa) : ojson(nullptr);
    dj["peaks"] = d->peaks;
    dj["yaw_deg"] = d->yaw * 180.0 / M_PI;  // the room's yaw the walls were voted in (0: not aligned)
    ojson corners = ojson::array();
    for (const auto& k : d->corners.corners)
      corners.push_back({short_float(k.x), short_float(k.y_ceil), short_float(k.y_floor)});
    dj["corners"] = corners;
    dj["floor_plan_unit"] = plan_json(d->plan_unit);
    j["decode"] = dj;
    if (d->valid && h_c && std::isfinite(*h_c) && *h_c > 0.0) {
      j["camera_height_m"] = *h_c;
      j["floor_plan_m"] = plan_json(d->metric_plan(*h_c));
    }
  }
  return j;
}

}  // namespace

nlohmann::ordered_json make_layout_json(const LayoutColumns& columns, const geometry::LayoutDecodeResult* decoded,
                                        std::optional<double> camera_height_m) {
  return make(columns, decoded, camera_height_m, "");
}

void write_layout_json(const std::string& path, const LayoutColumns& columns,
                       const geometry::LayoutDecodeResult* decoded, std::optional<double> camera_height_m) {
  const ojson j = make(columns, decoded, camera_height_m, path);
  std::string text;
  try {
    text = j.dump(1) + "\n";
  } catch (const nlohmann::json::exception& e) {  // invalid UTF-8 in the note
    throw Error(ErrorKind::InvalidArgument, "layout JSON '" + path + "': cannot encode: " + e.what());
  }
  write_file_atomic(path, text);
}

}  // namespace pagc::output
