#!/usr/bin/env bash
# A compiler launcher that logs each compile's wall time: "<seconds> <output file>" per line to
# $PAGC_COMPILE_TIMES (default compile_times.log in the current folder).
#   cmake -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/tools/scripts/compile_timer.sh ...
t0=$(date +%s%N)
"$@"
rc=$?
out=""
prev=""
for a in "$@"; do
  [[ $prev == -o ]] && out=$a
  prev=$a
done
t1=$(date +%s%N)
printf '%d.%09d %s\n' $(((t1 - t0) / 1000000000)) $(((t1 - t0) % 1000000000)) "$out" >>"${PAGC_COMPILE_TIMES:-compile_times.log}"
exit $rc
