#!/usr/bin/env bash
# Times test.sh's ASan build (the `sanitize` test targets, -O1 -g1, ASan+UBSan) from an empty
# folder with a given compiler and CMake generator, and prints wall and CPU time and the ten
# slowest compiles (tools/scripts/compile_timer.sh). Run nothing else meanwhile.
#   usage: tools/scripts/bench_asan_build.sh DIR COMPILER GENERATOR    e.g.
#          tools/scripts/bench_asan_build.sh /tmp/asan-gcc g++ "Unix Makefiles"
#          tools/scripts/bench_asan_build.sh /tmp/asan-clang clang++-14 Ninja
# DIR is removed first. Gold links by default; with clang, pass PAGC_LINKER_FLAGS="-DPAGC_GOLD_LINKER=OFF
# -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld" to link as test.sh does.
set -euo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: $0 DIR COMPILER GENERATOR" >&2
  exit 2
fi
dir=$1 cxx=$2 gen=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
[[ $(cd "$(dirname "$dir")" 2>/dev/null && pwd)/$(basename "$dir") != "$root"* ]] ||
  { echo "bench_asan_build: DIR must be outside the checkout ($root)" >&2; exit 2; }
rm -rf "$dir"
times="$dir.compile_times"
rm -f "$times"
# shellcheck disable=SC2086
cmake -S "$root" -B "$dir" -G "$gen" -DCMAKE_CXX_COMPILER="$cxx" ${PAGC_LINKER_FLAGS:-} \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DPAGC_SANITIZE=ON -DPAGC_BUILD_TESTS=ON -DCMAKE_CXX_COMPILER_LAUNCHER="$root/tools/scripts/compile_timer.sh" >/dev/null
mapfile -t tests < <(cd "$dir" && ctest -N -L sanitize | sed -nE 's/^ *Test +#[0-9]+: +([A-Za-z0-9_]+)$/\1/p')
echo "asan build: $cxx, $gen, ${#tests[@]} test targets, $(nproc) jobs"
export PAGC_COMPILE_TIMES=$times
/usr/bin/time -f "wall %e s, user %U s, sys %S s, %P of one core" \
  cmake --build "$dir" -j"$(nproc)" --target "${tests[@]}" >"$dir.log" 2>"$dir.time" ||
  { tail -20 "$dir.log" >&2; cat "$dir.time" >&2; exit 1; }
tail -1 "$dir.time"
awk '{s += $1; n++} END {printf "compiles: %d, %.0f s of compiler wall time in all\n", n, s}' "$times"
echo "slowest:"
sort -rn "$times" | head -10 | awk '{printf "  %6.1f s  %s\n", $1, $2}'
