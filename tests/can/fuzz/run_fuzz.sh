#!/usr/bin/env bash
# Builds the CAN fuzz harnesses with clang and runs each for a few seconds on its seed
# corpus (tests/can/fuzz/corpus/<harness>, never written to: new inputs go to the
# build folder). Usage: run_fuzz.sh BUILD_DIR [SECONDS]. Exits non-zero on any crash.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1"
seconds="${2:-5}"
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ is missing (make deps installs clang)"; exit 1; }
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j 2
for harness in dbc candump asc trc blf mdf4; do
    work="$build/corpus-$harness"
    mkdir -p "$work"
    # The binary seeds (CANedge MDF4 files of 70-200 KB) are read whole.
    case "$harness" in blf|mdf4) max_len=262144 ;; *) max_len=65536 ;; esac
    echo "== $harness: ${seconds}s"
    status=0
    "$build/${harness}_fuzz" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -print_final_stats=1 \
        -artifact_prefix="$build/crash-$harness-" "$work" "$here/corpus/$harness" > "$build/$harness.log" 2>&1 || status=$?
    tail -n 12 "$build/$harness.log"
    [ "$status" -eq 0 ] || { echo "run_fuzz.sh: $harness failed (exit $status; see $build/$harness.log)"; exit 1; }
done
echo "run_fuzz.sh: no crash"
