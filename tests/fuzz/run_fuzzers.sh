#!/usr/bin/env bash
# Builds every tests/fuzz/fuzz_*.cpp with clang-14 -fsanitize=fuzzer,address,undefined in its
# own build directory and runs each for SECONDS seconds from its seed corpus
# (tests/fuzz/corpus/<name without fuzz_>/, read-only; new inputs go to the build directory).
# Exits non-zero if any target crashes, leaks, trips a sanitizer or times out; the reproducer is
# left in <build>/artifacts/<target>/.
#   usage: tests/fuzz/run_fuzzers.sh SECONDS        (env: PAGC_FUZZ_BUILD_DIR, PAGC_FUZZ_ARGS)
set -uo pipefail

if [[ $# -ne 1 || ! "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 SECONDS (per fuzz target)" >&2
  exit 2
fi
secs=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${PAGC_FUZZ_BUILD_DIR:-$root/build-fuzz}

mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; echo "fuzz: configure failed" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)" || { echo "fuzz: build failed" >&2; exit 1; }

failed=()
for src in "$here"/fuzz_*.cpp; do
  name=$(basename "$src" .cpp)
  short=${name#fuzz_}
  work="$build/corpus/$short"
  artifacts="$build/artifacts/$name/"
  mkdir -p "$work" "$artifacts"
  args=(-max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$artifacts")
  [[ -f "$here/$short.dict" ]] && args+=(-dict="$here/$short.dict")
  dirs=("$work")
  [[ -d "$here/corpus/$short" ]] && dirs+=("$here/corpus/$short")
  echo "== $name: ${secs}s"
  # shellcheck disable=SC2086
  "$build/$name" "${args[@]}" ${PAGC_FUZZ_ARGS:-} "${dirs[@]}" >"$build/$name.log" 2>&1
  rc=$?
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  speed=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  cov=$(grep -oE 'cov: [0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  if [[ $rc -ne 0 ]]; then
    failed+=("$name")
    echo "   FAILED (exit $rc): see $build/$name.log; reproducer in $artifacts"
    grep -E 'ERROR|SUMMARY|==[0-9]+==|runtime error|terminate|deadly' "$build/$name.log" | head -20
  else
    echo "   ok: ${execs:-?} executions (${speed:-?}/s), coverage ${cov:-?} edges, corpus $(ls "$work" | wc -l) new inputs"
  fi
done

if [[ ${#failed[@]} -ne 0 ]]; then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all targets ran ${secs}s without a finding"
