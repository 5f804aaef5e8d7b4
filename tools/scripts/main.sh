#!/usr/bin/env bash
# The main job: install what is missing, build Release, show the device, and run a whole PAGCNet
# inference with `pagc infer`, writing every output into out/main/.
# The model is the tiny golden model of tests/data (seeded, untrained weights: the outputs show the
# engine works end to end, they are not meaningful depth) until a trained default model lands.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPAGC_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target pagc_cli
export LP_NUM_THREADS="${LP_NUM_THREADS:-$(nproc)}"
./build/bin/pagc info
./build/bin/pagc info tests/data/golden_tiny/weights.safetensors
./build/bin/pagc infer tests/data/golden_tiny/weights.safetensors tests/data/golden_tiny/image.png -o out/main
echo "main: outputs in $(pwd)/out/main"
ls -l out/main
