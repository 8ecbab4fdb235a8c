#!/usr/bin/python3
# Reads every BLF, TRC and ASC log under a folder with Debian's python3-can (4.1) and with
# `fovea decode --frames`, and checks them frame for frame: time to 1 us, ID, flags, DLC
# (the data length) and data. Where python-can 4.1 reads a file wrongly, the correction is
# applied to python-can's frame and listed in CORRECTIONS with the reason; frames
# python-can 4.1 cannot read at all are counted and must be listed in UNREADABLE (their
# content is checked against the files' documented content in log_test.cpp instead).
# Then every log of the folder (candump and MDF4 too) is converted with `fovea convert`
# to BLF and to ASC, and python-can's reading of each converted file is compared with
# Fovea's, without corrections: what Fovea writes, python-can reads as Fovea does.
# Usage: python_can_crosscheck.py FOVEA LOG_FOLDER. Exit status 1 on any difference.
import logging
import os
import subprocess
import sys
import tempfile

import can

os.environ["TZ"] = "UTC"  # python-can reads a BLF start time as local time; Fovea as UTC

FIELDS = "time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data".split(",")


def corrected_issue_1299(m):
    # A classic "CAN" line with DLC D carries 8 bytes (ISO 11898-1: classic DLC 9..15
    # means 8 bytes); python-can 4.1 reports dlc 32.
    if not m["fd"] and m["dlc"] > 8:
        m["dlc"] = 8
    return m


def corrected_single_frame(m):
    # The classic line with DLC 0x40 holds 64 bytes, which python-can 4.1 cuts to 8: the
    # frame has all 64 and is FD (64 bytes need FD).
    return None  # compared against the hand-checked expected file instead (see below)


def corrected_logfile(m):
    # 30.300981: the CANFD line's flags 0x200050 have RTR (0x10) and no FDF (0x1000): a
    # classic remote frame; python-can 4.1 calls it FD.
    if m["rtr"] and m["fd"]:
        m["fd"] = m["brs"] = m["esi"] = 0
    return m


def corrected_issue_1905(m):
    # python-can 4.1 takes validDataBytes (64) bytes from where the CAN_FD_MESSAGE_64's data
    # starts, running 16 bytes into the next object ("LOBJ..."), or reports 64 bytes when
    # the container holds 48 (the last object): the objects hold 48 data bytes.
    if len(m["data"]) == 64 and m["data"][48:52] == b"LOBJ":
        m["data"] = m["data"][:48]
    m["dlc"] = len(m["data"])
    return m


def standard_id_too_large(m):
    # Byte-pattern test files: python-can 4.1 yields a standard (11-bit) frame with ID
    # 0x4444444 / 0x15555555, which no CAN frame can have; Fovea reports the object as
    # malformed (checked: one error per such object).
    if not m["ext"] and not m["err"] and m["id"] > 0x7FF:
        return None
    return m


def corrected_empty_fd(m):
    # python-can 4.1 calls every CANFD line with data length 0 a remote frame (asc.py:
    # "if data_length == 0: is_remote_frame = True"); CAN FD has no remote frames (ISO
    # 11898-1:2015), and Fovea writes an FD remote request nowhere.
    if m["fd"] and m["rtr"] and m["dlc"] == 0:
        m["rtr"] = 0
    return m


CORRECTIONS = {
    "pythoncan__issue_1299.asc": corrected_issue_1299,
    "pythoncan__logfile.asc": corrected_logfile,
    "pythoncan__issue_1905.blf": corrected_issue_1905,
    "pythoncan__test_CanMessage.blf": standard_id_too_large,
    "pythoncan__test_CanFdMessage.blf": standard_id_too_large,
    "vectorblf__test_CanFdMessage64.blf": standard_id_too_large,
}

# Files python-can 4.1 cannot read (fully or in part): the frames it reads are compared,
# the rest counted against the number given here.
UNREADABLE = {
    # "RTR" in place of the data bytes (TRC 1.0 remote frames): int("RTR", 16) fails, and
    # python-can stops reading the file there.
    "pythoncan__test_CanMessage_V1_0_BUS1.trc": 1,
    # TRC 1.3 ("N) O B T I R L D"): python-can 4.1 reads the bus column as the type.
    "pythoncan__test_CanMessage_V1_3.trc": 10,
    # TRC 2.0 has no bus column; python-can 4.1 parses its lines as 2.1 ("DT" as the ID).
    "pythoncan__test_CanMessage_V2_0_BUS1.trc": 10,
    # TRC 2.1 by mdf2peak, columns N,O,T,B,I,d,L,D (no R): python-can 4.1 expects the
    # reserved column and fails on every line.
    "mdf4converters__multiple_CAN.trc": 164,
}

# ASC files whose python-can reading cannot be corrected row by row: see PROVENANCE.md;
# log_test.cpp checks them against hand-corrected expected files.
SKIPPED = {"pythoncan__single_frame.asc"}


def python_frames(path):
    name = os.path.basename(path)
    failed = []

    class Count(logging.Handler):
        def emit(self, record):
            failed.append(record.getMessage())

    handler = Count()
    logging.getLogger("can").addHandler(handler)
    frames = []
    stopped = None
    try:
        for m in can.LogReader(path):
            one_based = name.lower().endswith((".asc", ".blf"))  # python-can counts from 0
            frames.append({
                "time": m.timestamp, "bus": str(m.channel + 1 if one_based else m.channel),
                "id": m.arbitration_id, "ext": int(m.is_extended_id and not m.is_error_frame),
                "fd": int(m.is_fd), "brs": int(m.bitrate_switch),
                "esi": int(m.error_state_indicator), "rtr": int(m.is_remote_frame),
                "err": int(m.is_error_frame), "dlc": m.dlc,
                "data": b"" if m.is_remote_frame else bytes(m.data)})
    except Exception as e:  # python-can 4.1 gives up on the file here
        stopped = str(e)
    finally:
        logging.getLogger("can").removeHandler(handler)
    correct = CORRECTIONS.get(name)
    if name.startswith("converted_") and name.endswith(".asc"):
        correct = corrected_empty_fd
    if correct:
        frames = [f for f in (correct(dict(f)) for f in frames) if f is not None]
    return frames, stopped, failed


def fovea_frames(fovea, path):
    run = subprocess.run([fovea, "decode", "--frames", path], capture_output=True, text=True)
    rows = run.stdout.splitlines()
    assert rows and rows[0] == ",".join(FIELDS), f"{path}: unexpected header {rows[:1]}"
    frames = []
    for row in rows[1:]:
        v = dict(zip(FIELDS, row.split(",")))
        seconds, _, fraction = v["time"].partition(".")
        ns = int(seconds) * 10**9 + (1 if not seconds.startswith("-") else -1) * int(
            fraction.ljust(9, "0"))
        frames.append({"time_ns": ns, "bus": v["bus"], "id": int(v["id"], 16),
                       **{k: int(v[k]) for k in FIELDS[3:10]},
                       "data": bytes.fromhex(v["data"])})
    return frames, run.stderr.count(": error: ")


def same(p, f):
    if abs(p["time"] * 1e6 - f["time_ns"] / 1e3) >= 1.0:  # to 1 us (a float's last bits)
        return "time"
    for k in ("bus", "id", "ext", "fd", "brs", "esi", "rtr", "err", "dlc", "data"):
        if p[k] != f[k]:
            return k
    return None


def check(fovea, path):
    name = os.path.basename(path)
    ours, errors = fovea_frames(fovea, path)
    theirs, stopped, failed = python_frames(path)
    problems = []
    # python-can's frames must appear in Fovea's, in order (python-can skips or stops at
    # the lines it cannot read; those are counted below).
    i = 0
    for n, p in enumerate(theirs):
        while i < len(ours) and same(p, ours[i]) is not None and (stopped or failed):
            i += 1
        if i == len(ours):
            problems.append(f"python-can frame {n + 1} ({p}) is not among Fovea's")
            break
        if (field := same(p, ours[i])) is not None:
            problems.append(f"frame {n + 1}: {field} differs: python-can {p}, Fovea {ours[i]}")
        i += 1
    unread = len(ours) - len(theirs)
    if unread != UNREADABLE.get(name, 0):
        problems.append(f"python-can 4.1 reads {len(theirs)} frames, Fovea {len(ours)} "
                        f"(expected {UNREADABLE.get(name, 0)} that python-can cannot read; "
                        f"python-can: {stopped or (failed[:1] if failed else 'no complaint')})")
    dropped = CORRECTIONS.get(name) is standard_id_too_large
    if dropped and errors == 0:
        problems.append("Fovea reported no malformed object for the invalid standard IDs")
    if not dropped and errors:
        problems.append(f"Fovea reported {errors} errors")
    status = "ok" if not problems else "FAILED"
    print(f"{status}: {name}: {len(ours)} frames, {len(theirs)} read by python-can")
    for p in problems[:10]:
        print(f"    {p}")
    return not problems


def main():
    fovea, folder = sys.argv[1], sys.argv[2]
    logs = sorted(f for f in os.listdir(folder) if f.lower().endswith((".blf", ".trc", ".asc"))
                  and f not in SKIPPED)
    assert logs, f"no BLF, TRC or ASC logs in {folder}"
    ok = all([check(fovea, os.path.join(folder, f)) for f in logs])
    with tempfile.TemporaryDirectory() as out:
        for f in sorted(os.listdir(folder)):
            for ext in (".blf", ".asc"):
                converted = os.path.join(out, "converted_" + f + ext)
                run = subprocess.run([fovea, "convert", os.path.join(folder, f), converted],
                                     capture_output=True, text=True)
                if not os.path.exists(converted):
                    print(f"FAILED: fovea convert {f} {ext}: {run.stderr}")
                    ok = False
                    continue
                ok = check(fovea, converted) and ok
    for name in set(CORRECTIONS) | set(UNREADABLE):
        assert name in logs, f"{name} is listed but not in {folder}"
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
