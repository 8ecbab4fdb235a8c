#!/usr/bin/env bash
# make soak: long runs against faults and bad input, separate from make test; every
# figure goes to BUILD/soak/results.tsv (columns figure value goal unit pass).
#   run_soak.sh BUILD [PART...]    PART: kill_save damaged_replay modbus_faults vm flood
#                                  (default: all, in order)
# vm boots the vcan VM once (vm_parts.sh): disk full while recording, no listening socket;
# flood boots it again for the 30-minute two-bus flood into a recording run.
# The flood runs beside the parts that need no VM (they take about 25 minutes, the flood
# 31), at nice 10 so that their timings (Modbus's latencies within a poll period) keep
# the CPU they need; its figures are counts and memory, which hold at any rate. vm boots
# after the flood's VM is gone (one VM at a time). Each part's time is a `_seconds` row.
# FOVEA_SOAK_SCALE (default 1) scales every count and duration: 0.05 for a quick run;
# FOVEA_SOAK_OUT (default BUILD/soak) is where results.tsv and the parts' files go.
# Exit status: 0 when every row passes, 1 otherwise.
set -uo pipefail
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:?usage: run_soak.sh BUILD [PART...]}" && pwd)
shift
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(kill_save damaged_replay modbus_faults vm flood)

out=${FOVEA_SOAK_OUT:-$build/soak}
mkdir -p "$out"
export FOVEA_SOAK_RESULTS=$out/results.tsv
printf 'figure\tvalue\tgoal\tunit\tpass\n' > "$FOVEA_SOAK_RESULTS"
start=$(date +%s)

# run_part PART: one part, then its `PART_seconds` row.
run_part() {
    local part=$1 part_start
    echo "soak: $part (scale ${FOVEA_SOAK_SCALE:-1})" >&2
    part_start=$(date +%s)
    case $part in
        kill_save) "$source_dir/tests/soak/kill_save.sh" "$build/tests/fovea_soak_driver" \
            "$source_dir" "$out/kill_save" ;;
        damaged_replay) "$source_dir/tests/soak/damaged_replay.sh" "$build/bin/fovea" \
            "$source_dir" "$out/damaged_replay" ;;
        modbus_faults) "$source_dir/tests/soak/modbus_faults.sh" "$build/bin/fovea" \
            "$source_dir" "$out/modbus_faults" ;;
        vm) "$source_dir/tests/soak/vm_parts.sh" "$build" "$source_dir" "$out/vm" \
            'VcanDiskFull.*:VcanSockets.*' ;;
        flood) nice -n 10 "$source_dir/tests/soak/vm_parts.sh" "$build" "$source_dir" \
            "$out/flood" 'VcanFlood.*' ;;
    esac
    printf '%s_seconds\t%s\t-\ts\t-\n' "$part" "$(($(date +%s) - part_start))" >> "$FOVEA_SOAK_RESULTS"
}

for part in "${parts[@]}"; do
    case $part in
        kill_save|damaged_replay|modbus_faults|vm|flood) ;;
        *) echo "run_soak.sh: unknown part '$part' (kill_save, damaged_replay, modbus_faults, vm, flood)" >&2; exit 2 ;;
    esac
done
flood_pid=""
if printf '%s\n' "${parts[@]}" | grep -qx flood; then
    run_part flood &
    flood_pid=$!
fi
for part in "${parts[@]}"; do
    case $part in
        flood) ;;
        vm) [ -n "$flood_pid" ] && wait "$flood_pid"; flood_pid=""; run_part vm ;;
        *) run_part "$part" ;;
    esac
done
[ -n "$flood_pid" ] && wait "$flood_pid"
printf 'soak_seconds\t%s\t2700\ts\t%s\n' "$(($(date +%s) - start))" \
    "$( [ $(($(date +%s) - start)) -le 2700 ] && echo yes || echo no)" >> "$FOVEA_SOAK_RESULTS"
! cut -f5 "$FOVEA_SOAK_RESULTS" | grep -qx no
