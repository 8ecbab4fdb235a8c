#!/usr/bin/env bash
# Soak part c: Modbus faults over 10 minutes against Debian's pymodbus server on loopback
# (server killed and restarted, stopped with SIGSTOP, replies delayed past the response
# timeout, a socket that accepts and never answers, exception codes, garbled replies),
# one `fovea run` throughout; modbus_faults.py drives the schedule and judges the quality
# transitions in Fovea's --samples log against it. Every kind runs at least once, so a
# quick run takes about a minute.
#   modbus_faults.sh FOVEA SOURCE_DIR WORK   (FOVEA_SOAK_SCALE, FOVEA_SOAK_RESULTS: soak_lib.sh)
set -uo pipefail
fovea=$1 source_dir=$2 work=$3
. "$source_dir/tests/soak/soak_lib.sh"
seconds=$(soak_scaled 600)
rm -rf "$work" && mkdir -p "$work"
rows=$(/usr/bin/python3 "$source_dir/tests/soak/modbus_faults.py" "$fovea" \
    "$source_dir/tests/modbus/peers/pymodbus_server.py" "$work" "$seconds")
status=$?
[ -n "$rows" ] || soak_row modbus_faults_run "$status" 0 status no
while IFS=$'\t' read -r figure value goal unit pass; do
    soak_row "$figure" "$value" "$goal" "$unit" "$pass"
done <<< "$rows"
