#include "synth/scene_dressing_json.h"

namespace pagc::synth {
namespace {

using ojson = nlohmann::ordered_json;

ojson vec(const Eigen::Vector3d& v) { return ojson::array({v.x(), v.y(), v.z()}); }
ojson box_json(const AxisBox& b) { return {{"lo", vec(b.lo)}, {"hi", vec(b.hi)}}; }
ojson rect_json(const WallRect& r) {
  return {{"edge", r.edge}, {"along_m", {r.s0, r.s1}}, {"y_top", r.y_top}, {"y_bottom", r.y_bottom}};
}
const char* to_string(PropShape s) {
  switch (s) {
    case PropShape::Box: return "box";
    case PropShape::Cylinder: return "cylinder";
    case PropShape::Ellipsoid: return "ellipsoid";
  }
  return "?";
}

}  // namespace

ojson scene_dressing_json(const SynthScene& s) {
  ojson j;
  ojson lights = ojson::array();
  for (const AreaLight& l : s.lights)
    lights.push_back({{"kind", to_string(l.kind)},
                      {"shape", l.shape == LightShape::Disc ? "disc" : "rectangle"},
                      {"centre", vec(l.centre)},
                      {"half_u", vec(l.half_u)},
                      {"half_v", vec(l.half_v)},
                      {"normal", vec(l.normal)},
                      {"radiance", vec(l.radiance)},
                      {"window", l.window}});
  j["lights"] = lights;
  ojson legs = ojson::array();
  for (size_t i = 0; i < s.furniture.size(); ++i)
    if (s.furniture[i].on_legs) legs.push_back(i);
  j["furniture_on_legs"] = legs;  // indices into furniture: a 4 cm top on four legs inside the box
  ojson windows = ojson::array();
  for (const Window& w : s.windows)
    windows.push_back({{"rect", rect_json(w.rect)},
                       {"frame_width_m", w.frame_width},
                       {"mullions", w.mullions},
                       {"transom", w.transom},
                       {"blind_drop", w.blind_drop}});
  j["windows"] = windows;
  ojson doors = ojson::array();
  for (const ClosedDoor& d : s.doors) doors.push_back({{"rect", rect_json(d.rect)}, {"frame_width_m", d.frame_width}});
  j["closed_doors"] = doors;
  ojson art = ojson::array();
  for (const WallArt& a : s.art) art.push_back({{"rect", rect_json(a.rect)}, {"frame_width_m", a.frame_width}});
  j["wall_art"] = art;
  ojson props = ojson::array();
  for (const Prop& p : s.props)
    props.push_back({{"kind", to_string(p.kind)}, {"shape", to_string(p.shape)}, {"box", box_json(p.box)}});
  j["objects"] = props;
  ojson rugs = ojson::array();
  for (const Rug& g : s.rugs)
    rugs.push_back({{"lo", ojson::array({g.lo.x(), g.lo.y()})}, {"hi", ojson::array({g.hi.x(), g.hi.y()})}});
  j["rugs"] = rugs;
  const RealisticLook& l = s.look;
  j["look"] = {{"wall_finish", to_string(l.wall_finish)}, {"dirt", l.dirt},
               {"floor_gloss", l.floor_gloss},            {"ambient", l.ambient},
               {"exposure_bias", l.exposure_bias},        {"sky_radiance", vec(l.sky_radiance)},
               {"lamp_radiance", vec(l.lamp_radiance)},   {"lamps_on", l.lamps_on},
               {"to_sun", vec(l.to_sun)},                 {"sun_irradiance", l.sun_irradiance}};
  return j;
}

}  // namespace pagc::synth
