#!/usr/bin/env bash
# Builds the fuzz harnesses (tests/fuzz, with clang) and runs each one listed in
# targets.tsv on its seed corpus (tests/fuzz/corpus/<harness>, only read; what the fuzzer
# finds goes to the build folder).
#
#   run_fuzz.sh quick BUILD_DIR          `make test`: quick_runs executions per harness with a
#                                        fixed seed from the seeds alone, so a run repeats.
#   run_fuzz.sh full BUILD_DIR RESULTS   `make fuzz`: at least FUZZ_RUNS (1 M) executions per
#                                        harness, at most FUZZ_SECONDS (600) each, the corpus
#                                        kept between runs; writes RESULTS (TSV) with
#                                        executions, coverage, features and crashes per harness.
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
case "$mode" in
    quick) ;;
    full) [ -n "$results" ] || { echo "run_fuzz.sh: full needs a results file"; exit 2; } ;;
    *) echo "usage: run_fuzz.sh quick|full BUILD_DIR [RESULTS]"; exit 2 ;;
esac
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ is missing (make deps installs clang)"; exit 1; }
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j 2 ${FUZZ_ONLY:+--target "${FUZZ_ONLY}_fuzz"}
[ "$mode" = full ] && printf 'target\texecutions\tgoal\tcoverage\tfeatures\tcrashes\tpass\n' > "$results"

# The number after "name:" in libFuzzer's final report.
stat() { sed -n "s/.*$1: *\([0-9][0-9]*\).*/\1/p" "$2" | tail -n 1; }

failed=0
while IFS=$'\t' read -r harness max_len quick_runs; do
    case "$harness" in ''|'#'*) continue ;; esac
    [ -z "${FUZZ_ONLY:-}" ] || [ "$harness" = "$FUZZ_ONLY" ] || continue  # FUZZ_ONLY=mdf4: one harness
    # Apart, so that a quick run in `make test` never empties what `make fuzz` found.
    work="$build/corpus-$mode-$harness"
    if [ "$mode" = quick ]; then
        rm -rf "$work"
        limits=(-runs="$quick_runs" -seed=1)
    else
        limits=(-runs="$runs" -max_total_time="$seconds")
    fi
    mkdir -p "$work"
    rm -f "$build/crash-$harness-"*
    status=0
    "$build/${harness}_fuzz" "${limits[@]}" -max_len="$max_len" -timeout=30 -rss_limit_mb=4096 \
        -print_final_stats=1 -artifact_prefix="$build/crash-$harness-" \
        "$work" "$here/corpus/$harness" > "$build/$harness.log" 2>&1 || status=$?
    executions="$(stat stat::number_of_executed_units "$build/$harness.log")"
    crashes="$(find "$build" -maxdepth 1 -name "crash-$harness-*" | wc -l)"
    echo "== $harness: ${executions:-0} executions, exit $status, $crashes crash input(s)"
    if [ "$status" -ne 0 ]; then
        tail -n 30 "$build/$harness.log"
        echo "run_fuzz.sh: $harness failed (see $build/$harness.log)"
        failed=1
    fi
    if [ "$mode" = full ]; then
        pass=yes
        { [ "$status" -eq 0 ] && [ "${executions:-0}" -ge "$runs" ]; } || pass=no
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$harness" "${executions:-0}" "$runs" \
            "$(stat cov "$build/$harness.log")" "$(stat ft "$build/$harness.log")" \
            "$crashes" "$pass" >> "$results"
    fi
    # In quick mode a crash ends the run: the rest are not worth the wait in `make test`.
    [ "$mode" = quick ] && [ "$failed" -ne 0 ] && exit 1
done < "$here/targets.tsv"
[ "$failed" -eq 0 ] || exit 1
echo "run_fuzz.sh: no crash"
