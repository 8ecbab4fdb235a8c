#!/usr/bin/env bash
# Soak part a: kill -9 during a project save in place (a board edit, runtime/project_edit)
# and during a shelving-file update (runtime/alarms/shelving_store), 50 times each at
# random moments; afterwards the file under its name must be the old version or the new
# one, whole (fovea_soak_driver check-*). The writer saves in a tight loop, so every
# moment is inside some save: opening, writing, flushing or renaming the temporary file.
#   kill_save.sh DRIVER SOURCE_DIR WORK   (FOVEA_SOAK_SCALE, FOVEA_SOAK_RESULTS: soak_lib.sh)
set -uo pipefail
driver=$1 source_dir=$2 work=$3
. "$source_dir/tests/soak/soak_lib.sh"
kills=$(soak_scaled 50)
rm -rf "$work" && mkdir -p "$work"

# kill_loop NAME FILE PREPARE CHECK SAVE TEMPORARY: runs the writer `SAVE FILE`, kills
# it after 20 to 520 ms, counts a temporary file left behind (the kill landed inside a
# write) and runs CHECK.
kill_loop() {
    local what=$1 file=$2 prepare=$3 check=$4 save=$5 temporary=$6
    local whole=0 saved=0 leftovers=0 i
    for ((i = 0; i < kills; i++)); do
        $prepare
        "$driver" "$save" "$file" 2> "$work/$what.err" &
        local pid=$!
        sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.3f", 0.02 + 0.5 * r / 32768 }')"
        kill -9 "$pid" 2> /dev/null
        wait "$pid" 2> /dev/null
        if [ -s "$work/$what.err" ]; then
            echo "soak: the $what writer stopped by itself: $(cat "$work/$what.err")" >&2
        fi
        # A temporary file left behind: the kill landed inside a save's write.
        [ -e "$temporary" ] && leftovers=$((leftovers + 1))
        local version
        if version=$($check); then
            whole=$((whole + 1))
            # Killed after at least one save (not before the first).
            case $version in edited | first | second) saved=$((saved + 1)) ;; esac
        fi
    done
    soak_judge_equal "kill9_${what}_whole" "$whole" "$kills" runs
    soak_row "kill9_${what}_after_a_save" "$saved" "-" runs "-"
    soak_row "kill9_${what}_mid_write" "$leftovers" "-" runs "-"
}

project=$work/commented.toml
prepare_project() {
    cp "$source_dir/tests/data/edit/commented.toml" "$project"
    cp "$source_dir/models/demo/car.obj" "$work/car.obj"
    rm -f "$project".*
}
check_project() { "$driver" check-project "$project" "$source_dir/tests/data/edit/commented.toml"; }
kill_loop project_save "$project" prepare_project check_project save-project "$project.saving"

shelving=$work/shelving.tsv
prepare_shelving() { rm -f "$shelving" "$shelving".*; }
check_shelving() {
    # Killed before its first save: no file is the old version (no shelving).
    [ -e "$shelving" ] || { echo none; return 0; }
    "$driver" check-shelving "$shelving"
}
kill_loop shelving_update "$shelving" prepare_shelving check_shelving save-shelving "$shelving.saving"
