#!/usr/bin/env bash
# Builds every tests/fuzz/fuzz_*.cpp with clang-14 -fsanitize=fuzzer,address,undefined in its
# own build directory and runs each for SECONDS seconds from its seed corpus
# (tests/fuzz/corpus/<name without fuzz_>/, read-only; new inputs go to the build directory).
# Exits non-zero if any target crashes, leaks, trips a sanitizer or times out; the reproducer is
# left in <build>/artifacts/<target>/.
# Targets run side by side, PAGC_FUZZ_JOBS (the core count) at a time.
#   usage: tests/fuzz/run_fuzzers.sh SECONDS        (env: PAGC_FUZZ_BUILD_DIR, PAGC_FUZZ_ARGS, PAGC_FUZZ_JOBS)
set -uo pipefail

if [[ $# -ne 1 || ! "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 SECONDS (per fuzz target)" >&2
  exit 2
fi
secs=$1
# One target per core at a time: libFuzzer is single-threaded, so each target still gets SECONDS
# of one core, and the part takes ceil(targets / cores) x SECONDS instead of targets x SECONDS.
jobs=${PAGC_FUZZ_JOBS:-$(nproc)}
if [[ ! "$jobs" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz: PAGC_FUZZ_JOBS must be a positive whole number, not '$jobs'" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${PAGC_FUZZ_BUILD_DIR:-$root/build-fuzz}

mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; echo "fuzz: configure failed" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)" || { echo "fuzz: build failed" >&2; exit 1; }


fuzz_one() {  # fuzz_one <source>: runs the target, writes its rc to <build>/<name>.rc
  local name short work artifacts args dirs
  name=$(basename "$1" .cpp)
  short=${name#fuzz_}
  work="$build/corpus/$short"
  artifacts="$build/artifacts/$name/"
  mkdir -p "$work" "$artifacts"
  args=(-max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$artifacts")
  [[ -f "$here/$short.dict" ]] && args+=(-dict="$here/$short.dict")
  dirs=("$work")
  [[ -d "$here/corpus/$short" ]] && dirs+=("$here/corpus/$short")
  # shellcheck disable=SC2086
  "$build/$name" "${args[@]}" ${PAGC_FUZZ_ARGS:-} "${dirs[@]}" >"$build/$name.log" 2>&1
  echo $? >"$build/$name.rc"
}

sources=("$here"/fuzz_*.cpp)
echo "== ${#sources[@]} targets, ${secs}s each, $jobs at a time"
running=0
for src in "${sources[@]}"; do
  rm -f "$build/$(basename "$src" .cpp).rc"
  fuzz_one "$src" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n
    running=$((running - 1))
  fi
done
wait

failed=()
for src in "${sources[@]}"; do
  name=$(basename "$src" .cpp)
  work="$build/corpus/${name#fuzz_}"
  artifacts="$build/artifacts/$name/"
  rc=$(cat "$build/$name.rc" 2>/dev/null || echo "no exit status")
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  speed=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  cov=$(grep -oE 'cov: [0-9]+' "$build/$name.log" | tail -1 | grep -oE '[0-9]+$')
  echo "== $name: ${secs}s"
  if [[ $rc != 0 ]]; then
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
