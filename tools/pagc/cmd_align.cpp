// `pagc align IMAGE [-o OUT.png] [--json] [--source auto|xmp|lines]`: how far a panorama is from
// level and, with -o, the levelled (upright) panorama (docs/ALIGN.md). One line on stdout
// (pitch, roll, source, segments), or with --json the alignment as JSON; warnings (no usable
// source, corrupt XMP) as "pagc: warning: ..." lines on stderr, exit 0.
#include <cstdio>
#include <filesystem>

#include "panorama/align/alignment_json.h"
#include "panorama/align/pano_rotation.h"
#include "panorama/align/panorama_alignment.h"
#include "panorama/output/png_file.h"
#include "tools/pagc/cli_common.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct AlignOptions {
  std::string image;
  std::string output;
  std::string source = "auto";
  bool json = false;
};

int run_align(const AlignOptions& o) {
  if (!o.output.empty() && fs::path(o.output).extension() != ".png")
    throw CliError(kUsage, "-o '" + o.output + "': the upright panorama is written as PNG; name it *.png");
  require_readable_file(o.image, "image");
  const auto t0 = Clock::now();
  RgbImage image;
  std::vector<uint8_t> bytes;
  try {
    bytes = align::read_file_bytes(o.image);
    image = decode_panorama(bytes, o.image);
  } catch (const Error& e) {
    throw CliError(exit_code_for(e.kind()), e.what());
  }
  std::vector<std::string> warnings;
  const align::Alignment a = align::estimate_alignment(image, bytes, align::parse_align_source(o.source), &warnings);
  const double estimate_ms = ms_since(t0);
  if (!o.output.empty()) {
    const fs::path parent = fs::path(o.output).parent_path();
    if (!parent.empty()) prepare_output_dir(parent.string());
    const RgbImage upright = align::rotate_panorama(image, a.rotation);
    write_output([&] { output::write_png(o.output, output::bgr_mat_from_rgb(upright, "upright panorama", o.output)); });
  }
  for (const auto& w : warnings) print_error("warning: " + w);
  if (o.json) {
    nlohmann::ordered_json j;
    j["image"] = {{"path", o.image}, {"width", image.width}, {"height", image.height}};
    j["alignment"] = align::alignment_json(a);
    if (!o.output.empty()) j["upright_png"] = o.output;
    j["warnings"] = warnings;
    j["ms"] = estimate_ms;
    std::printf("%s\n", j.dump(2).c_str());
    return kOk;
  }
  std::string how = a.source;
  if (a.source == "vanishing-point") {
    char buf[160];
    std::snprintf(buf, sizeof buf, ", %d of %d segments, residual %.3f deg", a.segments, a.segments_detected,
                  a.residual_deg);
    how += buf;
  } else if (a.source == "none") {
    how += ": " + a.note;
  }
  std::printf("%s: pitch %.3f deg, roll %.3f deg (source %s)%s\n", o.image.c_str(), a.pitch_deg, a.roll_deg,
              how.c_str(), o.output.empty() ? "" : (", upright panorama " + o.output).c_str());
  return kOk;
}

}  // namespace

Command add_align_command(CLI::App& app) {
  auto o = std::make_shared<AlignOptions>();
  CLI::App* sub = app.add_subcommand("align", "pitch and roll of a panorama (XMP or line segments); levels it");
  sub->add_option("IMAGE", o->image, "a JPEG/PNG equirectangular panorama (2:1)")->required();
  sub->add_option("-o,--output", o->output, "write the upright (levelled) panorama to this PNG");
  sub->add_option("--source", o->source,
                  "'auto': the file's XMP GPano pitch/roll, else the vertical vanishing point of its line segments; "
                  "'xmp': the XMP pose only; 'lines': the vanishing point only")
      ->check(CLI::IsMember({"auto", "xmp", "lines"}))
      ->capture_default_str();
  sub->add_flag("--json", o->json, "print the estimate as JSON (source, pitch, roll, rotation, segments)");
  sub->footer(
      "Convention (docs/ALIGN.md): the camera axes x right, y down, z forward; d_upright = R d_photo with\n"
      "R = Rx(pitch) Rz(roll); pitch is the elevation of the photo's centre above the horizon, roll > 0 turns\n"
      "the horizon counter-clockwise in the photo (Google Photo Sphere XMP). The heading is kept. No usable\n"
      "source (no XMP pose, too few straight edges): source none, the identity, a warning, exit 0.\n\n" +
      std::string(exit_code_help()));
  return {sub, [o] { return run_align(*o); }};
}

}  // namespace pagc::cli
