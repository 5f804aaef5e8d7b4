#!/usr/bin/env bash
# The main job: install what is missing, build Release, show the device and the default model,
# and run it with `pagc infer` on a synthetic panorama the repo ships (models/example/, rendered by
# pagc-synth from a seed never used in training), writing every output into out/main/; then
# `pagc eval` scores it against that panorama's exact ground truth.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPAGC_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target pagc_cli
export LP_NUM_THREADS="${LP_NUM_THREADS:-$(nproc)}"
MODEL=models/pagc-synth128.safetensors
./build/bin/pagc info
./build/bin/pagc info "$MODEL"
./build/bin/pagc infer "$MODEL" models/example/synth-00990003.png -o out/main
./build/bin/pagc eval "$MODEL" models/example/eval.txt --csv out/main/eval.csv
echo "main: outputs in $(pwd)/out/main"
ls -l out/main
