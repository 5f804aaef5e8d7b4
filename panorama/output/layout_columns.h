#pragma once
// The network's per-column layout (S_room, docs/spec/GEOMETRY.md §2.1) as the layout writers take it.
#include <string>
#include <vector>

namespace pagc::output {

struct LayoutColumns {
  int height = 0;                   // grid height the boundary rows refer to (the network's H)
  std::vector<float> phi_ceil;      // W, φ_c in radians (< 0 above the horizon, §1.1)
  std::vector<float> phi_floor;     // W, φ_f in radians (> 0)
  std::vector<float> corner_logit;  // W, or empty when not available
  int width() const { return static_cast<int>(phi_ceil.size()); }
};

// Throws Error(InvalidArgument) "<what> '<path>': ..." unless height > 0, phi_ceil is non-empty,
// phi_floor has the same size, and corner_logit is empty or of that size too.
void require_layout_columns(const LayoutColumns& c, const std::string& what, const std::string& path);

}  // namespace pagc::output
