#!/usr/bin/env bash
# Soak part b: `fovea replay` of damaged CAN logs (candump, ASC, TRC; damage_log.py makes
# them: bytes that are not hex where hex belongs, a cut in the middle of a frame, frame
# lines shuffled). Every run must end without a crash (exit 0 or 1, no signal, no
# sanitizer report) and count exactly the damage: the frames of the reference less the
# damaged ones, and one malformed record per damaged one. BLF (damage_blf.py, python-can
# the second reader): a container's signature or zlib data damaged, the file cut inside
# a container, containers shuffled; each damaged container reported at its byte offset.
# MDF4 (damage_mdf4.py, the writer tests/support/mdf4_writer.py knows where each block
# and record is): a data block's id or deflate data damaged, the file cut inside a
# record (finalized and unfinalized), a record ID unknown, DataLength impossible.
#   damaged_replay.sh FOVEA SOURCE_DIR WORK   (FOVEA_SOAK_SCALE, FOVEA_SOAK_RESULTS: soak_lib.sh)
set -uo pipefail
fovea=$1 source_dir=$2 work=$3
. "$source_dir/tests/soak/soak_lib.sh"
seeds=$(soak_scaled 20)
logs=$source_dir/tests/data/can/logs
rm -rf "$work" && mkdir -p "$work"

# crashed LOG STATUS: true (and counted in `crashes`) when fovea's exit status is a crash:
# 0 is clean, 1 input errors; anything else (a signal, 2 usage, 3 timeout) is one.
crashed() {
    [ "$2" -gt 1 ] || return 1
    crashes=$((crashes + 1))
    echo "soak: $1: exit $2: $(tail -5 "$work/last.out")" >&2
}

# counts LOG: "FRAMES MALFORMED STATUS" from fovea replay's summary line.
counts() {
    local out status
    out=$("$fovea" replay --dbc "$dbc" --log "$1" --headless --speed max 2>&1)
    status=$?
    echo "$out" > "$work/last.out"
    local line
    line=$(grep -o 'replayed [0-9]* frames.*[0-9]* malformed' <<< "$out" | tail -1)
    local frames=${line#replayed } malformed
    frames=${frames%% *}
    malformed=$(grep -o '[0-9]* malformed' <<< "$line" | cut -d' ' -f1)
    echo "${frames:--} ${malformed:--} $status"
}

# damaged_logs.dbc names one message of each log: replay needs something to decode.
dbc=$source_dir/tests/soak/damaged_logs.dbc
for entry in candump:canboat__candumpSample3.txt asc:pythoncan__logfile.asc \
             trc:mdf4converters__multiple_CAN.trc; do
    format=${entry%%:*} clean=$logs/${entry#*:}
    for mode in flip truncate shuffle; do
        runs=0 exact=0 crashes=0 damaged=0 counted=0
        for ((seed = 1; seed <= seeds; seed++)); do
            damaged_log=$work/$format.$mode.$seed
            expect=$(/usr/bin/python3 "$source_dir/tests/soak/damage_log.py" "$format" "$mode" \
                "$clean" "$damaged_log" "$seed") || { echo "soak: damage_log.py failed" >&2; continue; }
            reference=$(sed 's/.*reference=\([^ ]*\).*/\1/' <<< "$expect")
            lost=$(sed 's/.*lost=\([0-9]*\).*/\1/' <<< "$expect")
            more=$(sed 's/.*malformed=\([0-9]*\).*/\1/' <<< "$expect")
            read -r ref_frames ref_malformed _ <<< "$(counts "$reference")"
            read -r frames malformed status <<< "$(counts "$damaged_log")"
            runs=$((runs + 1))
            crashed "$damaged_log" "$status" && continue
            damaged=$((damaged + more))
            if [ "$malformed" = - ] || [ "$ref_malformed" = - ]; then
                echo "soak: $damaged_log: no replay summary: $(tail -3 "$work/last.out")" >&2
                continue
            fi
            counted=$((counted + malformed - ref_malformed))
            if [ "$frames" = "$((ref_frames - lost))" ] && [ "$malformed" = "$((ref_malformed + more))" ]; then
                exact=$((exact + 1))
            else
                echo "soak: $damaged_log: $frames frames, $malformed malformed; expected" \
                     "$((ref_frames - lost)) and $((ref_malformed + more))" >&2
            fi
        done
        soak_judge_equal "replay_${format}_${mode}_crashes" "$crashes" 0 runs
        soak_judge_equal "replay_${format}_${mode}_damage_counted" "$counted" "$damaged" records
        soak_judge_equal "replay_${format}_${mode}_exact" "$exact" "$runs" runs
    done
done

# BLF: python-can writes the candump log above as a BLF file of 37 containers of 64 frames.
blf_clean=$work/clean.blf
/usr/bin/python3 "$source_dir/tests/soak/damage_blf.py" clean "$logs/canboat__candumpSample3.txt" \
    "$blf_clean" || echo "soak: damage_blf.py clean failed" >&2
read -r ref_frames ref_malformed _ <<< "$(counts "$blf_clean")"
# field NAME TEXT: the number after NAME= in damage_blf.py's (or damage_mdf4.py's) line.
field() { sed "s/.*$1=\([-0-9]*\).*/\1/" <<< "$2"; }
# read_expectation LINE: what the damage script says the damaged file holds: the container
# (block) reported, frames lost (lost_min..lost_max), malformed records added (more), and
# whether that count is exact.
read_expectation() {
    container=$(field container "$1") lost_min=$(field lost_min "$1")
    lost_max=$(field lost_max "$1") more=$(field malformed "$1") exact=$(field exact "$1")
}
# judge_expected LOG FRAMES MALFORMED: a damaged file's counts against its expectation
# (read_expectation) and the clean file's (ref_frames, ref_malformed); counts `met`.
judge_expected() {
    local frames_ok=no malformed_ok=no
    [ "$2" -ge $((ref_frames - lost_max)) ] && [ "$2" -le $((ref_frames - lost_min)) ] &&
        frames_ok=yes
    if [ "$exact" = 1 ]; then
        [ "$3" = "$((ref_malformed + more))" ] && malformed_ok=yes
    else
        [ "$3" -ge "$((ref_malformed + more))" ] && malformed_ok=yes
    fi
    if [ $frames_ok = yes ] && [ $malformed_ok = yes ]; then
        met=$((met + 1))
    else
        echo "soak: $1: $2 frames, $3 malformed; expected" \
             "$((ref_frames - lost_max))-$((ref_frames - lost_min)) and" \
             "$((ref_malformed + more))$([ "$exact" = 1 ] || echo ' or more')" >&2
    fi
}
for mode in header zlib truncate shuffle; do
    runs=0 met=0 crashes=0 damaged=0 counted=0 containers=0 reported=0
    for ((seed = 1; seed <= seeds; seed++)); do
        damaged_log=$work/blf.$mode.$seed.blf
        expect=$(/usr/bin/python3 "$source_dir/tests/soak/damage_blf.py" "$mode" "$blf_clean" \
            "$damaged_log" "$seed") || { echo "soak: damage_blf.py failed" >&2; continue; }
        read_expectation "$expect"
        read -r frames malformed status <<< "$(counts "$damaged_log")"
        runs=$((runs + 1))
        crashed "$damaged_log" "$status" && continue
        if [ "$malformed" = - ] || [ "$ref_malformed" = - ]; then
            echo "soak: $damaged_log: no replay summary: $(tail -3 "$work/last.out")" >&2
            continue
        fi
        damaged=$((damaged + more))
        counted=$((counted + malformed - ref_malformed))
        if [ "$container" -ge 0 ]; then
            containers=$((containers + 1))
            grep -q -F "$damaged_log:$container: error:" "$work/last.out" &&
                reported=$((reported + 1))
        fi
        judge_expected "$damaged_log" "$frames" "$malformed"
    done
    soak_judge_equal "replay_blf_${mode}_crashes" "$crashes" 0 runs
    # Every damaged container is a malformed record at least (exactly, for header).
    pass=no
    [ "$counted" -ge "$damaged" ] && pass=yes
    soak_row "replay_blf_${mode}_damage_counted" "$counted" ">=$damaged" records $pass
    [ "$mode" = shuffle ] ||
        soak_judge_equal "replay_blf_${mode}_reported_at_offset" "$reported" "$containers" containers
    soak_judge_equal "replay_blf_${mode}_as_expected" "$met" "$runs" runs
done

# MDF4 (damage_mdf4.py; the writer tests/support/mdf4_writer.py is the second reader: it
# says where each block and record went). Counted through `fovea convert`, the same
# reader as replay's, which lists each malformed record at its offset.
# convert_counts FILE: "FRAMES MALFORMED STATUS".
convert_counts() {
    local out status frames more
    out=$("$fovea" convert "$1" "$work/converted.log" 2>&1)
    status=$?
    echo "$out" > "$work/last.out"
    frames=$(sed -n 's/^fovea convert: \([0-9]*\) frames from .*/\1/p' <<< "$out" | tail -1)
    more=$(sed -n 's/.*and \([0-9]*\) more malformed records.*/\1/p' <<< "$out" | tail -1)
    echo "${frames:--} $(($(grep -c ': error: ' <<< "$out") + ${more:-0})) $status"
}
candump_log=$logs/canboat__candumpSample3.txt
for mode in block_id deflate truncate cut_unfinalized record_id length; do
    mdf4_clean=$work/mdf4.$mode.clean.MF4
    /usr/bin/python3 "$source_dir/tests/soak/damage_mdf4.py" clean "$mode" "$candump_log" \
        "$mdf4_clean" || echo "soak: damage_mdf4.py clean failed" >&2
    read -r ref_frames ref_malformed _ <<< "$(convert_counts "$mdf4_clean")"
    runs=0 met=0 crashes=0 damaged=0 counted=0 containers=0 reported=0 written=-
    for ((seed = 1; seed <= seeds; seed++)); do
        damaged_log=$work/mdf4.$mode.$seed.MF4
        expect=$(/usr/bin/python3 "$source_dir/tests/soak/damage_mdf4.py" "$mode" "$candump_log" \
            "$damaged_log" "$seed") || { echo "soak: damage_mdf4.py failed" >&2; continue; }
        read_expectation "$expect"
        written=$(field written "$expect")
        read -r frames malformed status <<< "$(convert_counts "$damaged_log")"
        runs=$((runs + 1))
        crashed "$damaged_log" "$status" && continue
        if [ "$frames" = - ]; then
            echo "soak: $damaged_log: no convert summary: $(tail -3 "$work/last.out")" >&2
            continue
        fi
        damaged=$((damaged + more))
        counted=$((counted + malformed - ref_malformed))
        containers=$((containers + 1))
        grep -q -F "$damaged_log:$container: error:" "$work/last.out" && reported=$((reported + 1))
        judge_expected "$damaged_log" "$frames" "$malformed"
    done
    # The clean file reads whole: every frame the writer wrote, nothing malformed.
    soak_judge_equal "convert_mdf4_${mode}_clean_frames" "$ref_frames/$ref_malformed" "$written/0" \
        frames/malformed
    soak_judge_equal "convert_mdf4_${mode}_crashes" "$crashes" 0 runs
    pass=no
    [ "$counted" -ge "$damaged" ] && pass=yes
    soak_row "convert_mdf4_${mode}_damage_counted" "$counted" ">=$damaged" records $pass
    soak_judge_equal "convert_mdf4_${mode}_reported_at_offset" "$reported" "$containers" files
    soak_judge_equal "convert_mdf4_${mode}_as_expected" "$met" "$runs" runs
done
