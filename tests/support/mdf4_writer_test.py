#!/usr/bin/python3
"""The test-only MDF4 writer (mdf4_writer.py) against Fovea's MDF4 reader, one way only.

    mdf4_writer_test.py FOVEA SOURCE_DIR WORK_DIR

1. Every variant is written from a real candump log (tests/data, read by python-can's
   candump reader, not ours) and from a small candump log written here with the forms
   the real one lacks (FD with BRS/ESI, 64 bytes, remote, extended, error, two buses);
   `fovea decode --frames` of each file must give python-can's frames, with no error.
   The writer is checked by Fovea and never the other way round: nothing here decides
   what a frame is from Fovea's reading of the writer's files.
2. The writer's blocks beside a real CANedge file's: the same CG and CN names, SI bus
   type, CG flags and path separator; where the real file differs, the comment says.
"""

import os
import struct
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mdf4_writer  # noqa: E402

FIELDS = "time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data".split(",")

# Forms the real log lacks, in the candump -l syntax python-can 4.1 reads.
MIXED = """\
(1700000000.000100) can0 123#DEADBEEF
(1700000000.000200) can1 1ABCDEF0#0102
(1700000000.000300) can0 321#R
(1700000000.000400) can1 12345678#R
(1700000000.000500) can0 7FF##1001122334455667788990011
(1700000000.000600) can1 18DAF110##3{}
(1700000000.000700) can0 20000080#0000000000000000
(1700000000.000800) can0 000#
(1700000000.000900) can1 456##2
(1700000000.001000) can0 333#R4
(1700000001.500000) can1 0AB#0011223344556677
""".format("".join(f"{i:02X}" for i in range(64)))

# A first frame of no data: its VLSD entry is empty before any other (found by mdf4_fuzz:
# the reader passed memcpy a null pointer; the sanitizer build of `make test` reports it).
EMPTY_FIRST = """\
(1700000000.000000) can0 000#
(1700000000.000100) can0 123#01
"""


def expected(frames):
    """The rows `fovea decode --frames` must print for the writer's frames."""
    rows = []
    for f in frames:
        seconds, ns = divmod(f.t_ns, 10**9)
        length = f.dlc if f.remote else len(f.data)
        ident = f"{f.id:08X}" if f.extended or f.error else f"{f.id:03X}"
        rows.append(",".join([f"{seconds}.{ns // 1000:06d}", str(f.bus), ident,
                              str(int(f.extended)), str(int(f.fd)), str(int(f.brs)),
                              str(int(f.esi)), str(int(f.remote)), str(int(f.error)),
                              str(length), f.data.hex().upper()]))
    return rows


def decode(fovea, path):
    run = subprocess.run([fovea, "decode", "--frames", path], capture_output=True, text=True)
    rows = run.stdout.splitlines()
    return rows[1:] if rows and rows[0] == ",".join(FIELDS) else None, run.stderr


def check_variants(fovea, logs, work):
    failures = 0
    for log in logs:
        frames, _ = mdf4_writer.frames_from_candump(log)
        want = expected(frames)
        for name, options in mdf4_writer.VARIANTS.items():
            out = os.path.join(work, f"{os.path.basename(log)}.{name}.MF4")
            # Blocks of 4 frames in the small log: its DL and HL lists have several too.
            per_block = 4 if len(frames) < 64 else 64
            data, _ = mdf4_writer.write(frames, records_per_block=per_block, **options)
            with open(out, "wb") as f:
                f.write(data)
            got, errors = decode(fovea, out)
            problem = None
            if got is None:
                problem = f"no frames table: {errors.strip()[:300]}"
            elif ": error: " in errors or ": warning: " in errors or "runtime error" in errors:
                problem = f"Fovea reports: {errors.strip()[:300]}"
            elif got != want:
                first = next((i for i, (a, b) in enumerate(zip(got, want)) if a != b),
                             min(len(got), len(want)))
                problem = (f"{len(got)} frames, {len(want)} written; first difference at "
                           f"frame {first + 1}: Fovea {got[first:first + 1]}, "
                           f"written {want[first:first + 1]}")
            print(f"{'FAILED' if problem else 'ok'}: {os.path.basename(out)}: {len(want)} frames,"
                  f" {len(data)} bytes")
            if problem:
                print(f"    {problem}")
                failures += 1
    return failures


def blocks_of(path):
    """{(CG name, ...): facts} of every CAN CG of an MDF4 file, by walking its links."""
    d = open(path, "rb").read()

    def block(o):
        n = struct.unpack_from("<Q", d, o + 16)[0]
        length = struct.unpack_from("<Q", d, o + 8)[0]
        return d[o + 2:o + 4].decode(), struct.unpack_from(f"<{n}Q", d, o + 24), \
            d[o + 24 + 8 * n:o + length]

    def text(o):
        return block(o)[2].split(b"\0")[0].decode() if o else ""

    groups = {}
    dg = block(64)[1][0]
    while dg:
        _, dg_links, _ = block(dg)
        cg = dg_links[1]
        while cg:
            _, links, data = block(cg)
            flags, separator = struct.unpack_from("<HH", data, 16)
            source = block(links[3]) if links[3] else None
            facts = {"flags": flags, "separator": separator,
                     "source": (text(source[1][0]), source[2][0], source[2][1]) if source else None,
                     "channels": {}}
            todo = [links[1]]
            while todo:
                cn = todo.pop()
                while cn:
                    _, cn_links, cn_data = block(cn)
                    cn_type, sync = cn_data[0], cn_data[1]
                    cn_flags = struct.unpack_from("<I", cn_data, 12)[0]
                    facts["channels"][text(cn_links[2])] = (cn_type, sync, cn_flags & 1 << 10)
                    if cn_links[1] and block(cn_links[1])[0] == "CN":
                        todo.append(cn_links[1])
                    cn = cn_links[0]
            groups[text(links[2]) or f"VLSD {struct.unpack_from('<Q', data)[0]}"] = facts
            cg = links[0]
        dg = dg_links[0]
    return groups


def check_beside_canedge(real, written):
    """The writer's CAN_DataFrame CG against a CANedge file's. Where they differ on
    purpose: CANedge has no ESI member (we write one: FD frames carry it), packs the ID at
    bit 3 and BusChannel at bit 2 (not compared: where a field sits is the CN's business),
    sets cn_flags bit 3 (value range valid) on BusChannel, and logs LIN_Frame groups."""
    ours, theirs = blocks_of(written), blocks_of(real)
    problems = []
    a, b = ours["CAN_DataFrame"], theirs["CAN_DataFrame"]
    for key in ("flags", "separator", "source"):
        if a[key] != b[key]:
            problems.append(f"CG {key}: ours {a[key]}, CANedge {b[key]}")
    for name, facts in b["channels"].items():
        if name not in a["channels"]:
            problems.append(f"CANedge's channel {name} is missing")
        elif a["channels"][name] != facts:
            problems.append(f"channel {name}: ours (type, sync, bus event) "
                            f"{a['channels'][name]}, CANedge {facts}")
    extra = set(a["channels"]) - set(b["channels"])
    if extra != {"CAN_DataFrame.ESI"}:
        problems.append(f"channels CANedge does not have: {sorted(extra)}")
    # Both hold DataBytes in a VLSD CG (cg_flags bit 0) of the same data group.
    flags = [[g["flags"] for k, g in side.items() if k.startswith("VLSD")] for side in (ours, theirs)]
    if flags[0] != [1] or flags[1] != [1]:
        problems.append(f"VLSD CG flags: ours {flags[0]}, CANedge {flags[1]}")
    print(f"{'FAILED' if problems else 'ok'}: blocks beside {os.path.basename(real)}")
    for p in problems:
        print(f"    {p}")
    return len(problems)


def main():
    fovea, source, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    mixed = os.path.join(work, "mixed.log")
    with open(mixed, "w", encoding="ascii") as f:
        f.write(MIXED)
    empty_first = os.path.join(work, "empty_first.log")
    with open(empty_first, "w", encoding="ascii") as f:
        f.write(EMPTY_FIRST)
    logs = os.path.join(source, "tests/data/can/logs")
    failures = check_variants(
        fovea, [os.path.join(logs, "canboat__candumpSample3.txt"), mixed, empty_first], work)
    # The CLI, as the soak scripts use it.
    cli = os.path.join(work, "cli.MF4")
    subprocess.run([sys.executable, os.path.join(os.path.dirname(__file__), "mdf4_writer.py"),
                    "--variant", "unsorted-vlsdcg", "--frames-from", mixed, cli], check=True)
    failures += check_beside_canedge(os.path.join(logs, "csselectronics__00000001-60B621D9.MF4"),
                                     cli)
    print(f"{failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
