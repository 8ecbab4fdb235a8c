# Shared by the soak parts (tests/soak/*.sh), sourced, not run.
# FOVEA_SOAK_RESULTS: the results.tsv rows go to (columns figure value goal unit pass);
# FOVEA_SOAK_SCALE: a factor on every repetition count and duration (1 = the full soak,
# 0.05 for a quick run while developing).

FOVEA_SOAK_SCALE=${FOVEA_SOAK_SCALE:-1}
FOVEA_SOAK_RESULTS=${FOVEA_SOAK_RESULTS:-/dev/stdout}

# soak_scaled N: N times the scale, at least 1.
soak_scaled() {
    awk -v n="$1" -v s="$FOVEA_SOAK_SCALE" 'BEGIN { v = int(n * s + 0.5); print (v < 1 ? 1 : v) }'
}

# soak_row FIGURE VALUE GOAL UNIT PASS(yes|no): one row of results.tsv, echoed to stderr.
soak_row() {
    printf '%s\t%s\t%s\t%s\t%s\n' "$@" >> "$FOVEA_SOAK_RESULTS"
    printf 'soak: %-40s %12s (goal %s %s) %s\n' "$1" "$2" "$3" "$4" "$5" >&2
}

# soak_judge FIGURE VALUE GOAL UNIT: a row that passes when VALUE equals GOAL.
soak_judge_equal() {
    local pass=no
    [ "$2" = "$3" ] && pass=yes
    soak_row "$1" "$2" "$3" "$4" "$pass"
}
