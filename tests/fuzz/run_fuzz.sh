#!/usr/bin/env bash
# Builds the fuzz harnesses (tests/fuzz, with clang) and runs each one listed in
# targets.tsv on its seed corpus (tests/fuzz/corpus/<harness>, only read; what the fuzzer
# finds goes to the build folder).
#
#   run_fuzz.sh quick BUILD_DIR          `make test`: quick_runs executions per harness with a
#                                        fixed seed from the seeds alone, so a run repeats;
#                                        one harness after the other, stopping at a crash.
#   run_fuzz.sh full BUILD_DIR RESULTS   `make fuzz`: each harness until FUZZ_RUNS (1 M)
#                                        executions, at most FUZZ_SECONDS (600) each, FUZZ_JOBS
#                                        (default: the number of cores) harnesses at once, each
#                                        its own process and BUILD_DIR/<harness>.log; the corpus
#                                        kept between runs; writes RESULTS (TSV, in targets.tsv
#                                        order) with executions, coverage, features and crashes.
#
# FUZZ_ONLY=<harness> builds and runs that harness alone.
#
# Exits non-zero on any crash, leak or 30 s timeout (the input is kept as BUILD_DIR/crash-*;
# copy it into the harness's corpus folder and add a unit test when fixing it).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mode="$1"
build="$2"
results="${3:-}"
runs="${FUZZ_RUNS:-1000000}"
seconds="${FUZZ_SECONDS:-600}"
jobs="${FUZZ_JOBS:-$(nproc)}"
case "$mode" in
    quick) ;;
    full) [ -n "$results" ] || { echo "run_fuzz.sh: full needs a results file"; exit 2; } ;;
    *) echo "usage: run_fuzz.sh quick|full BUILD_DIR [RESULTS]"; exit 2 ;;
esac
[ "$jobs" -ge 1 ] 2>/dev/null || { echo "run_fuzz.sh: FUZZ_JOBS must be a whole number >= 1, not '$jobs'"; exit 2; }
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ is missing (make deps installs clang)"; exit 1; }
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j 2 ${FUZZ_ONLY:+--target "${FUZZ_ONLY}_fuzz"}

# The number after "name:" in libFuzzer's final report.
stat() { sed -n "s/.*$1: *\([0-9][0-9]*\).*/\1/p" "$2" | tail -n 1; }

# Runs one harness (name, max_len, quick_runs) to its end: its output in
# BUILD_DIR/<harness>.log, its exit status in BUILD_DIR/<harness>.status (read by report()
# once the harness has ended, so that harnesses run side by side keep apart).
run_harness() {
    local harness="$1" max_len="$2" quick_runs="$3" limits status=0
    # Apart, so that a quick run in `make test` never empties what `make fuzz` found.
    local work="$build/corpus-$mode-$harness"
    if [ "$mode" = quick ]; then
        rm -rf "$work"
        limits=(-runs="$quick_runs" -seed=1)
    else
        limits=(-runs="$runs" -max_total_time="$seconds")
    fi
    mkdir -p "$work"
    rm -f "$build/crash-$harness-"* "$build/$harness.status"
    "$build/${harness}_fuzz" "${limits[@]}" -max_len="$max_len" -timeout=30 -rss_limit_mb=4096 \
        -print_final_stats=1 -artifact_prefix="$build/crash-$harness-" \
        "$work" "$here/corpus/$harness" > "$build/$harness.log" 2>&1 || status=$?
    echo "$status" > "$build/$harness.status"
}

# What one harness's run gave; returns non-zero when it failed.
report() {
    local harness="$1" status executions crashes pass=yes
    status="$(cat "$build/$harness.status" 2>/dev/null || echo 1)"
    executions="$(stat stat::number_of_executed_units "$build/$harness.log")"
    crashes="$(find "$build" -maxdepth 1 -name "crash-$harness-*" | wc -l)"
    echo "== $harness: ${executions:-0} executions, exit $status, $crashes crash input(s)"
    if [ "$mode" = full ]; then
        { [ "$status" -eq 0 ] && [ "${executions:-0}" -ge "$runs" ]; } || pass=no
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$harness" "${executions:-0}" "$runs" \
            "$(stat cov "$build/$harness.log")" "$(stat ft "$build/$harness.log")" \
            "$crashes" "$pass" >> "$results"
    fi
    [ "$status" -eq 0 ] && return 0
    tail -n 30 "$build/$harness.log"
    echo "run_fuzz.sh: $harness failed (see $build/$harness.log)"
    return 1
}

harnesses=()
failed=0
while IFS=$'\t' read -r harness max_len quick_runs; do
    case "$harness" in ''|'#'*) continue ;; esac
    [ -z "${FUZZ_ONLY:-}" ] || [ "$harness" = "$FUZZ_ONLY" ] || continue  # FUZZ_ONLY=mdf4: one harness
    harnesses+=("$harness")
    if [ "$mode" = quick ]; then
        # A crash ends the run: the rest are not worth the wait in `make test`.
        run_harness "$harness" "$max_len" "$quick_runs"
        report "$harness" || exit 1
        continue
    fi
    # At most `jobs` harnesses at once: wait for one to end before starting the next.
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    echo "-- $harness started"
    run_harness "$harness" "$max_len" "$quick_runs" < /dev/null &
done < "$here/targets.tsv"

if [ "$mode" = full ]; then
    wait
    printf 'target\texecutions\tgoal\tcoverage\tfeatures\tcrashes\tpass\n' > "$results"
    for harness in "${harnesses[@]}"; do report "$harness" || failed=1; done
fi
[ "$failed" -eq 0 ] || exit 1
echo "run_fuzz.sh: no crash"
