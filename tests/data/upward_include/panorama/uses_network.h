#pragma once
// Fixture for the layer check (tests/CMakeLists.txt, layer_check_*): the CPU panorama library
// including the network, a sideways include between layers that do not depend on each other.
#include "network/graph.h"
