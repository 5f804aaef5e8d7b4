#!/usr/bin/env bash
# The whole test suite: install what is missing, then three parts, each of which must pass:
#   release  Release build in build/ and every test under CTest on lavapipe with the Khronos
#            validation layer (a validation message fails the test that caused it)
#   asan     ASan+UBSan build (clang-14, Ninja) of the host code in build-asan/ (-O1 -g1) and the tests labelled
#            `sanitize` (a `// pagc-sanitize:` line in the test file); any sanitizer report, leak
#            outside the Vulkan driver libraries (tests/sanitize/lsan.supp) or failure fails it
#   fuzz     tests/fuzz/run_fuzzers.sh: every libFuzzer target for PAGC_FUZZ_SECONDS (60) seconds
# Exits non-zero on the first failing part and prints the time of each part at the end.
# Env: PAGC_TEST_PARTS ("release asan fuzz"), PAGC_BUILD_DIR (build), PAGC_ASAN_BUILD_DIR
# (build-asan), PAGC_FUZZ_BUILD_DIR (build-fuzz), PAGC_FUZZ_SECONDS (60).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
bash tools/scripts/install_deps.sh --test
jobs=$(nproc)
export LP_NUM_THREADS="${LP_NUM_THREADS:-$jobs}"
parts=${PAGC_TEST_PARTS:-release asan fuzz}
build=${PAGC_BUILD_DIR:-build}
asan_build=${PAGC_ASAN_BUILD_DIR:-build-asan}
fuzz_seconds=${PAGC_FUZZ_SECONDS:-60}

times=()
report() {
  local rc=$?
  ((${#times[@]})) && printf 'test.sh: %s\n' "${times[@]}"
  ((rc)) && echo "test.sh: FAILED (exit $rc)" >&2
  return $rc
}
trap report EXIT
timed() {  # timed <label> <command...>
  local t0=$SECONDS
  "${@:2}"
  times+=("$1 $((SECONDS - t0)) s")
}

release() {
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPAGC_BUILD_TESTS=ON >/dev/null
  timed "release build" cmake --build "$build" -j"$jobs"
  # One test per core: much of a lavapipe test is single-threaded (LLVM compiling its pipelines,
  # the CPU references). On this 2-core VM the suite took 580 s serially, 376 s with -j2.
  timed "release ctest" bash -c "cd '$build' && ctest -j$jobs --output-on-failure --timeout 1800"
}

asan() {
  # -O1 -g1: a third of the -O2 -g compile time, still line numbers in reports; asserts stay on.
  # clang-14 and Ninja: 204 s here against GCC and make's 419 s for the same 35 test targets (40 %
  # less compiler CPU overall, most of it in the json-heavy files; Ninja starts a target's
  # objects before the libraries below it are linked, so both cores stay busy). A second
  # compiler also checks that the code is portable C++17 (docs/PERFORMANCE.md, "The test command").
  local cache="$asan_build/CMakeCache.txt"
  if [[ -f $cache ]] && ! { grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$cache" && grep -q '^CMAKE_CXX_COMPILER:.*clang++-14$' "$cache"; }; then
    # Only CMake's own state: enough to change generator and compiler, and harmless whatever
    # folder PAGC_ASAN_BUILD_DIR names.
    echo "asan: $asan_build was configured with another generator or compiler: configuring it afresh"
    rm -rf "$cache" "$asan_build/CMakeFiles"
  fi
  # lld, not gold: gold prints ~130 "Cannot export local symbol '__asan_…'" warnings per clang ASan
  # link (4716 lines in one run); lld links the 36 test executables in 6 s without them.
  cmake -S . -B "$asan_build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
    -DPAGC_GOLD_LINKER=OFF -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DPAGC_SANITIZE=ON -DPAGC_BUILD_TESTS=ON >/dev/null
  local tests
  mapfile -t tests < <(cd "$asan_build" && ctest -N -L sanitize | sed -nE 's/^ *Test +#[0-9]+: +([A-Za-z0-9_]+)$/\1/p')
  ((${#tests[@]})) || { echo "asan: no test is labelled sanitize" >&2; return 1; }
  timed "asan build (${#tests[@]} tests)" cmake --build "$asan_build" -j"$jobs" --target "${tests[@]}"
  export ASAN_OPTIONS="detect_leaks=1:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
  timed "asan ctest" bash -c "cd '$asan_build' && ctest -j$jobs -L sanitize --output-on-failure --timeout 1800"
}

fuzz() {
  timed "fuzz (build + ${fuzz_seconds} s per target)" env PAGC_FUZZ_BUILD_DIR="${PAGC_FUZZ_BUILD_DIR:-$root/build-fuzz}" \
    bash tests/fuzz/run_fuzzers.sh "$fuzz_seconds"
}

total0=$SECONDS
for p in $parts; do
  case $p in
    release | asan | fuzz) echo "== test.sh: $p"; "$p" ;;
    *) echo "test.sh: unknown part '$p' (expected release, asan, fuzz)" >&2; exit 2 ;;
  esac
done
times+=("total $((SECONDS - total0)) s")
