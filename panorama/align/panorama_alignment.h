#pragma once
// Which rotation levels a panorama, and from what (docs/ALIGN.md):
//   Auto   the file's XMP GPano pose when it has one, else the vertical vanishing point;
//   Xmp    the XMP pose only;
//   Lines  the vertical vanishing point only (ignores any XMP pose).
// When the chosen source gives nothing (no pose in the file, too few straight edges) the result
// is source "none" with the identity rotation and a warning: not a failure. Corrupt XMP is
// ignored with a warning.
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/align/gravity_rotation.h"
#include "panorama/align/vertical_vanishing.h"
#include "panorama/image_input.h"

namespace pagc::align {

enum class AlignSource { Auto, Xmp, Lines };

// "auto" | "xmp" | "lines"; throws Error(InvalidArgument) otherwise.
AlignSource parse_align_source(const std::string& name);
const char* align_source_name(AlignSource s);

// file_bytes: the image file as read (for its XMP), may be empty. Warnings are appended.
Alignment estimate_alignment(const RgbImage& image, const std::vector<uint8_t>& file_bytes, AlignSource source,
                             std::vector<std::string>* warnings, const VanishingOptions& lines = {});

// The file's bytes (for the XMP packet); throws Error(BadFile) naming it when unreadable.
std::vector<uint8_t> read_file_bytes(const std::string& path);

}  // namespace pagc::align
