#!/usr/bin/env bash
# Builds the Sparkplug fuzz harness with clang and runs it for a few seconds on its seed
# corpus (tests/sparkplug/fuzz/corpus, never written to: new inputs go to the build
# folder). Usage: run_fuzz.sh BUILD_DIR [SECONDS]. Exits non-zero on any crash.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1"
seconds="${2:-5}"
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ is missing (make deps installs clang)"; exit 1; }
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j 2
work="$build/corpus"
mkdir -p "$work"
echo "== sparkplug: ${seconds}s"
status=0
"$build/sparkplug_fuzz" -max_total_time="$seconds" -max_len=65536 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$build/crash-" "$work" "$here/corpus" > "$build/sparkplug.log" 2>&1 || status=$?
tail -n 12 "$build/sparkplug.log"
[ "$status" -eq 0 ] || { echo "run_fuzz.sh: sparkplug failed (exit $status; see $build/sparkplug.log)"; exit 1; }
echo "run_fuzz.sh: no crash"
