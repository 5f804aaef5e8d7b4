#pragma once
// Which wall range the fusion stage uses (network/room_fusion.h): raw, the network's per-column
// boundaries; manhattan, the decoded floor-plan polygon. Standard library only: the public API
// (api/pagc.h, ModelLoadOptions::mode) uses this type.
namespace pagc {

enum class FusionMode { Raw, Manhattan };

}  // namespace pagc
