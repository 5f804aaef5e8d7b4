// Layout of the room-scalars buffer; mirrors ops/room_scalars.h (change both together).
// Needs the specialization constant W (columns) declared before the include.
const uint RS_HC = 0u;
const uint RS_HU = 1u;
const uint RS_H_POSE = 2u;
const uint RS_HU_POSE = 3u;
const uint RS_H_GEO = 4u;
const uint RS_HU_GEO = 5u;
const uint RS_KAPPA = 6u;
const uint RS_Z1 = 7u;
const uint RS_VALID_COLUMNS = 8u;
const uint RS_HEIGHT_SOURCE = 9u;
const uint RS_CEILING_SOURCE = 10u;
const uint RS_LAYOUT_VALID = 11u;
const uint RS_WALL_MODE = 12u;
const uint RS_FINITE_COLUMNS = 13u;
const uint RS_HEADER = 16u;

const uint RS_COL_VALID = RS_HEADER + 0u * W;
const uint RS_COL_HEIGHT = RS_HEADER + 1u * W;
const uint RS_COL_CEILING = RS_HEADER + 2u * W;
const uint RS_COL_RHO = RS_HEADER + 3u * W;
const uint RS_COL_CEILING_USED = RS_HEADER + 4u * W;
const uint RS_COL_PHI_CEIL = RS_HEADER + 5u * W;
const uint RS_COL_PHI_FLOOR = RS_HEADER + 6u * W;

// Host wall-range buffer.
const uint HW_KAPPA = 0u;
const uint HW_MODE = 1u;
const uint HW_HEADER = 4u;

// Bit-pattern tests: immune to any fast-math folding of isnan/isinf.
bool rs_finite(float v) { return (floatBitsToUint(v) & 0x7f800000u) != 0x7f800000u; }
float rs_nan() { return uintBitsToFloat(0x7fc00000u); }
float rs_inf() { return uintBitsToFloat(0x7f800000u); }
