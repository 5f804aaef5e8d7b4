#pragma once
// Fixture for the layer check: the API may use both the network and the panorama library.
#include "network/graph.h"
#include "panorama/image_input.h"
