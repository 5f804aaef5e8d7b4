#pragma once
// Fixture for the layer check (tests/CMakeLists.txt, layer_check_*): engine including ops.
#include "ops/gemm.h"
