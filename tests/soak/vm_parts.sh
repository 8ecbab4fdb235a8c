#!/usr/bin/env bash
# Soak parts that need real vcan: one boot of the test VM (tests/can/vm/run_vm_tests.sh,
# with the binaries, data and host files ctest's can_vm_tests gives it) running the
# vcan driver's tests named by FILTER (a --gtest_filter). Each test prints its figures
# as "soak-row<TAB>figure<TAB>value<TAB>goal<TAB>unit<TAB>pass" lines (fovea_run.h
# soak_row), which go to results.tsv as they are; each test's own verdict becomes a row
# vm_<Suite.Test> (goal: passed).
# The tests see FOVEA_SOAK_SCALE (default 1) and the VM's time limit grows with it (the
# flood runs 30 minutes at scale 1).
#   vm_parts.sh BUILD SOURCE_DIR WORK FILTER   (FOVEA_SOAK_RESULTS: soak_lib.sh)
set -uo pipefail
build=$1 source_dir=$2 work=$3 filter=$4
. "$source_dir/tests/soak/soak_lib.sh"
rm -rf "$work" && mkdir -p "$work"
# can_vm_tests's command line as ctest has it, with our folder and test filter.
mapfile -d '' command < <(ctest --test-dir "$build" -R '^can_vm_tests$' --show-only=json-v1 |
    /usr/bin/python3 -c '
import json, sys
work, filt, scale = sys.argv[1], sys.argv[2], sys.argv[3]
args = json.load(sys.stdin)["tests"][0]["command"]
args[args.index("--work") + 1] = work
cut = args.index("--")
driver = args[cut + 1]
timeout = str(int(600 + 1800 * 1.2 * float(scale)))
args = (args[:cut] + ["--timeout", timeout, "--", "env", "FOVEA_SOAK_SCALE=" + scale, driver,
        "--gtest_color=no", "--gtest_filter=" + filt])
sys.stdout.write("\0".join(args) + "\0")' "$work" "$filter" "${FOVEA_SOAK_SCALE:-1}")
[ ${#command[@]} -gt 0 ] || { soak_row vm_boot 0 1 runs no; exit 0; }
"${command[@]}" > "$work/vm.out" 2>&1
status=$?
tr -d '\r' < "$work/console.log" > "$work/console.txt" 2>/dev/null
grep -a $'^soak-row\t' "$work/console.txt" | while IFS=$'\t' read -r _ figure value goal unit pass; do
    soak_row "$figure" "$value" "$goal" "$unit" "$pass"
done
tests=0
while read -r verdict name; do
    tests=$((tests + 1))
    soak_judge_equal "vm_$name" "$verdict" OK test
done < <(grep -aoE '^\[ +(OK|FAILED) +\] [A-Za-z0-9_]+\.[A-Za-z0-9_]+' "$work/console.txt" |
         sed -E 's/^\[ +([A-Z]+) +\] /\1 /' | sort -u -k2,2)
[ "$tests" -gt 0 ] || soak_row "vm_tests_run" 0 ">0" tests no
[ "$status" -eq 0 ] || echo "soak: the VM run failed (exit $status): $work/vm.out" >&2
