#!/usr/bin/env bash
# The main job: install what is missing, build Release, run pagc.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPAGC_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target pagc_cli
export LP_NUM_THREADS="${LP_NUM_THREADS:-$(nproc)}"
./build/bin/pagc info
