#!/usr/bin/env bash
# Host memory and wall time of one `pagc infer` process on large photos (docs/PERFORMANCE.md,
# "Host memory for large photos"): the example room upscaled (bicubic, JPEG q90) to 8192x4096
# and 16384x8192, each run under /usr/bin/time -v; prints peak RSS (KiB) and wall time per case.
# Usage: tools/scripts/bench_large_photo.sh [BUILD_DIR (build)]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build}/bin/pagc
model=models/pagc-synth128.safetensors
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work" <<'PY'
import sys
from PIL import Image
im = Image.open('models/example/synth-00990003.png').convert('RGB')
for w in (8192, 16384):
    im.resize((w, w // 2), Image.BICUBIC).save(f'{sys.argv[1]}/room{w}.jpg', quality=90)
PY
export LP_NUM_THREADS=${LP_NUM_THREADS:-2}
run() {  # run <label> <photo> [flags...]
  local out="$work/out"; rm -rf "$out"; mkdir "$out"
  local rc=0
  /usr/bin/time -v "$bin" infer "$model" "$2" -o "$out" "${@:3}" >/dev/null 2>"$work/time.txt" || rc=$?
  printf '%-32s rc %d  peak RSS %s KiB  wall %s\n' "$1" "$rc" \
    "$(awk -F': ' '/Maximum resident/{print $2}' "$work/time.txt")" \
    "$(awk -F': ' '/Elapsed/{print $2}' "$work/time.txt")"
}
run "8192x4096, photo size" "$work/room8192.jpg"
run "16384x8192, model size" "$work/room16384.jpg" --output-size model
run "16384x8192, photo size (refused)" "$work/room16384.jpg"
