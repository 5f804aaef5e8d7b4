#pragma once
// Fixture for the layer check: ops including engine and base is allowed.
#include "base/error.h"
#include "engine/context.h"
