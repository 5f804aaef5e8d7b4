#!/usr/bin/env bash
# The whole test suite: install what is missing, build Release, run every test on lavapipe with
# the Khronos validation layer (a validation message fails the test that caused it).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install_deps.sh --test
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPAGC_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$(nproc)"
export LP_NUM_THREADS="${LP_NUM_THREADS:-$(nproc)}"
cd build && ctest --output-on-failure --timeout 1800
