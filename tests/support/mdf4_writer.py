#!/usr/bin/python3
"""A test-only writer of small ASAM MDF 4.1 bus-logging files (CAN), standard library only.

    mdf4_writer.py --variant NAME --frames-from CANDUMP_LOG OUT.MF4 [--records-per-block N]
                   [--first N] [--group-per-kind]
    mdf4_writer.py --list                       the variant names, one a line

It exists because no Debian package writes MDF4 (asammdf is not in Debian 12, python-can
4.1 has no MDF4 module): the fuzz seeds (tests/fuzz/corpus/mdf4) and the damaged-replay
soak (tests/soak/damage_mdf4.py) need files whose every block and record is known. The
block layouts follow ASAM MDF 4.1.1 section 5 (cited per block below) and the channel
names the "ASAM MDF Bus Logging" associated standard (CAN_DataFrame, CAN_RemoteFrame,
CAN_ErrorFrame with members <structure>.ID, .IDE, .DLC, ...).

Compared with the CANedge files in tests/data/can/logs (same CG names, CN names, SI
source "CAN" of type 2 = bus and bus type 2 = CAN, CG flags bus event + plain bus event,
path separator '.', CN flag bus event), the files written here differ in:
- the record layout: fields sit on byte boundaries mostly (CANedge packs ID at bit 3,
  BusChannel at bit 2 of byte 13 ...); a reader must not care where they are;
- the time channel is a float64 of seconds without conversion (CANedge: a float64 with
  a linear CC of factor 1e-9 ... here variant `time-ns` writes uint64 ns with such a CC);
- no MD comments, no Dir / ErrorType semantics beyond a plain field, cycle counters real;
- CG names: CAN_DataFrame / CAN_RemoteFrame / CAN_ErrorFrame as in 00000001-60B621D9
  (unsorted, data frames and LIN only) and 00000005-60FEB5A8 (sorted, finalized, one DG
  per CG); 00000001-63BEF5CD names its 66 CGs by bus and direction (CAN9_Rx, ...).

write(frames, **options) returns the file's bytes and a Layout that says where every
data block and record went, so damage can be put where a test wants it.
"""

import argparse
import struct
import sys
import zlib
from dataclasses import dataclass, field

# ASAM MDF 4.1 section 5.3, table 9: id_unfin_flags bits (CANedge writes 37 = bits 0, 2, 5).
UNFIN_CYCLE_COUNTERS, UNFIN_LAST_DT_LENGTH, UNFIN_VLSD_CG_BYTES = 1 << 0, 1 << 2, 1 << 5

# FD data lengths by DLC (ISO 11898-1: DLC 9..15 are 12..64 bytes).
FD_LENGTHS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]


@dataclass
class Frame:
    t_ns: int  # absolute time (ns since 1970)
    bus: int  # BusChannel, 1-based
    id: int = 0
    extended: bool = False
    fd: bool = False
    brs: bool = False
    esi: bool = False
    remote: bool = False
    error: bool = False
    data: bytes = b""
    dlc: int = 0  # remote frames: the requested length; others: derived from data


def dlc_of(frame):
    if frame.remote:
        return frame.dlc
    n = len(frame.data)
    return n if n <= 8 else FD_LENGTHS.index(n)


# Variants the reader handles (adapters/can/mdf4*): name -> write() options.
VARIANTS = {
    "sorted-dt": dict(layout="sorted", databytes="fixed", blocks="dt"),
    "unsorted-dt": dict(layout="unsorted", databytes="fixed", blocks="dt"),
    "sorted-sd": dict(layout="sorted", databytes="sd", blocks="dt"),
    "unsorted-sd-dl": dict(layout="unsorted", databytes="sd", blocks="dl"),
    "unsorted-vlsdcg": dict(layout="unsorted", databytes="vlsdcg", blocks="dt"),
    "sorted-dl": dict(layout="sorted", databytes="fixed", blocks="dl"),
    "sorted-dz": dict(layout="sorted", databytes="fixed", blocks="dz"),
    "unsorted-vlsdcg-dz": dict(layout="unsorted", databytes="vlsdcg", blocks="dz"),
    "sorted-dz-transposed": dict(layout="sorted", databytes="fixed", blocks="dzt"),
    "sorted-sd-dz": dict(layout="sorted", databytes="sd", blocks="dz"),
    "unfinalized": dict(layout="unsorted", databytes="vlsdcg", blocks="dt", finalized=False),
    "unfinalized-dl": dict(layout="sorted", databytes="fixed", blocks="dl", finalized=False),
    "time-ns": dict(layout="sorted", databytes="fixed", blocks="dt", time_ns=True),
}


class Block:
    """One block (section 5.2): '##' + id, u64 length, u64 link count, links, data.
    Links are Blocks (resolved to their offsets when written) or 0."""

    def __init__(self, block_id, links=(), data=b"", length=None):
        self.id = block_id
        self.links = list(links)
        self.data = bytes(data)
        self.length = length  # the length field when it must lie (unfinalized DT)
        self.offset = None

    def size(self):
        return 24 + 8 * len(self.links) + len(self.data)

    def encode(self):
        links = [link.offset if isinstance(link, Block) else link for link in self.links]
        length = self.size() if self.length is None else self.length
        head = struct.pack("<4s4xQQ", b"##" + self.id.encode(), length, len(links))
        return head + struct.pack(f"<{len(links)}Q", *links) + self.data


def text_block(text):
    """TX (section 5.5): UTF-8 text, NUL-terminated, padded to 8 bytes."""
    raw = text.encode() + b"\0"
    return Block("TX", data=raw + b"\0" * (-len(raw) % 8))


def source_block():
    """SI (section 5.11): name and path "CAN", si_type 2 (bus), si_bus_type 2 (CAN)."""
    return Block("SI", [text_block("CAN"), text_block("CAN"), 0], struct.pack("<BBB5x", 2, 2, 0))


def linear_block(a0, a1):
    """CC (section 5.17) of type 1, linear: phys = a0 + a1 * raw."""
    data = struct.pack("<BBHHHdd", 1, 0, 0, 0, 2, 0.0, 0.0) + struct.pack("<dd", a0, a1)
    return Block("CC", [0, 0, 0, 0], data)


# cn_type, cn_data_type and cn_flags (section 5.16, tables 42-44).
CN_FIXED, CN_VLSD, CN_MASTER = 0, 1, 2
DT_UINT, DT_FLOAT, DT_BYTES = 0, 4, 10
CN_BUS_EVENT = 1 << 10


def channel(name, byte, bits, bit=0, data_type=DT_UINT, cn_type=CN_FIXED, sync=0, members=0,
            conversion=0, signal_data=0, flags=CN_BUS_EVENT):
    """CN (section 5.16): links next, composition, name, source, conversion, data, unit,
    comment; data type, sync, data type, bit offset, byte offset, bit count, flags, then
    invalidation bit, precision, attachments and the ranges (unused: 0)."""
    data = struct.pack("<BBBBIIII BBH6d", cn_type, sync, data_type, bit, byte, bits, flags, 0, 0,
                       0, 0, *([0.0] * 6))
    return Block("CN", [0, members, text_block(name), 0, conversion, signal_data, 0, 0], data)


def chain(blocks):
    """Links each block's first link (next) to the one after it; returns the first."""
    for a, b in zip(blocks, blocks[1:]):
        a.links[0] = b
    return blocks[0] if blocks else 0


# Record layouts (bytes of the record without its ID): time at 0, the frame structure
# from 8: BusChannel u8 at 8, ID u32 at 9 (29 bits, IDE in bit 31), DLC bits 0-3 of byte
# 13, EDL bit 4, BRS bit 5, ESI bit 6, Dir bit 7, DataLength u8 at 14, DataBytes from 15.
KINDS = ("CAN_DataFrame", "CAN_RemoteFrame", "CAN_ErrorFrame")
RECORD_SIZE_REMOTE, RECORD_SIZE_ERROR = 15, 10


def kind_of(frame):
    return 2 if frame.error else 1 if frame.remote else 0


def members(kind, databytes, width, signal_data):
    """The CN chain of a CAN_* structure's members (Bus Logging standard, CAN chapter)."""
    p = KINDS[kind] + "."
    cns = [channel(p + "BusChannel", 8, 8)]
    if kind == 2:
        return cns + [channel(p + "ErrorType", 9, 8)]
    cns += [channel(p + "ID", 9, 29), channel(p + "IDE", 12, 1, bit=7),
            channel(p + "DLC", 13, 4), channel(p + "DataLength", 14, 8)]
    if kind == 0:
        cns += [channel(p + "EDL", 13, 1, bit=4), channel(p + "BRS", 13, 1, bit=5),
                channel(p + "ESI", 13, 1, bit=6)]
        if databytes == "fixed":
            cns.append(channel(p + "DataBytes", 15, 8 * width, data_type=DT_BYTES))
        else:  # VLSD: the record holds a u64 offset into the signal data (section 5.16.1)
            cns.append(channel(p + "DataBytes", 15, 64, data_type=DT_BYTES, cn_type=CN_VLSD,
                               signal_data=signal_data))
    cns.append(channel(p + "Dir", 13, 1, bit=7))
    return cns


def record_of(frame, width, vlsd_offset, time_ns, start_ns):
    """The record of one frame (layout above), without its record ID."""
    rel = frame.t_ns - start_ns
    out = struct.pack("<Q", rel) if time_ns else struct.pack("<d", rel / 1e9)
    out += struct.pack("<B", frame.bus)
    if frame.error:
        return out + b"\x01"
    flags = dlc_of(frame) | frame.fd << 4 | frame.brs << 5 | frame.esi << 6
    length = 0 if frame.remote else len(frame.data)
    out += struct.pack("<IBB", frame.id | frame.extended << 31, flags, length)
    if frame.remote:
        return out
    if vlsd_offset is not None:
        return out + struct.pack("<Q", vlsd_offset)
    return out + frame.data.ljust(width, b"\0")


@dataclass
class Placed:
    """A data block as written: its offset, id, and the frames (indices into the input)
    and records (file offset, length, frame index or None for VLSD records) in it."""
    offset: int
    id: str
    group: int  # the DG's index
    frames: list = field(default_factory=list)
    records: list = field(default_factory=list)
    length: int = 0  # bytes of the block in the file


@dataclass
class Layout:
    data_blocks: list = field(default_factory=list)  # Placed DT/DZ blocks of records
    signal_blocks: list = field(default_factory=list)  # Placed SD/DZ blocks of VLSD data
    lists: list = field(default_factory=list)  # offsets of DL and HL blocks
    groups: list = field(default_factory=list)  # per DG: its CG record IDs by kind name
    record_id_size: int = 0
    size: int = 0


class _Chunk:
    """A run of whole records bound for one data block, and what it holds."""

    def __init__(self):
        self.data = bytearray()
        self.entries = []  # (position in chunk, length, frame index or None)

    def add(self, raw, frame_index):
        self.entries.append((len(self.data), len(raw), frame_index))
        self.data += raw


def split(records, per_block):
    """Chunks of `per_block` frames' records each (VLSD records stay with their frame)."""
    chunks, chunk, frames = [], _Chunk(), 0
    for raw, index in records:
        if index is not None and frames == per_block:
            chunks.append(chunk)
            chunk, frames = _Chunk(), 0
        chunk.add(raw, index)
        frames += index is not None
    return chunks + [chunk] if chunk.entries else chunks


def data_blocks(chunks, kind, blocks, columns):
    """The block that a DG's or CN's data link points to and its data blocks: a DT/SD
    (section 5.20/5.21), a DL (5.22) of them, or an HL (5.26) over a DL of DZ blocks
    (5.25: deflate, or transposition + deflate with `columns` as dz_zip_parameter)."""
    if blocks == "dt":
        whole = _Chunk()
        for c in chunks:
            base = len(whole.data)
            whole.data += c.data
            whole.entries += [(base + p, n, i) for p, n, i in c.entries]
        chunks = [whole]
    out = []
    for c in chunks:
        if blocks in ("dt", "dl"):
            out.append((Block(kind, data=c.data), c))
            continue
        raw, zip_type = bytes(c.data), 0
        if blocks == "dzt" and columns and len(raw) >= columns:
            zip_type, rows = 1, len(raw) // columns
            cut = rows * columns
            raw = bytes(raw[r * columns + k] for k in range(columns) for r in range(rows)) + raw[cut:]
        packed = zlib.compress(raw, 9)
        head = struct.pack("<2sBxIQQ", kind.encode(), zip_type, columns if zip_type else 0,
                           len(c.data), len(packed))
        out.append((Block("DZ", data=head + packed), c))
    if blocks == "dt":
        return out[0][0], out
    dl_data = struct.pack("<B3xI", 0, len(out))  # dl_flags 0: dl_offset per block follows
    position = 0
    for _, c in out:
        dl_data += struct.pack("<Q", position)
        position += len(c.data)
    dl = Block("DL", [0] + [b for b, _ in out], dl_data)
    if blocks == "dl":
        return dl, out
    # HL (section 5.26): hl_flags bit 0 (equal length) off, hl_zip_type of the DZ blocks.
    return Block("HL", [dl], struct.pack("<HB5x", 0, 1 if blocks == "dzt" else 0)), out


def channel_group(kind, record_id, frames, databytes, width, time_ns, sd_target):
    """CG (section 5.14) of one CAN_* kind: its master time channel and the structure."""
    conversion = linear_block(0.0, 1e-9) if time_ns else 0
    time = channel("Timestamp", 0, 64, data_type=DT_UINT if time_ns else DT_FLOAT,
                   cn_type=CN_MASTER, sync=1, conversion=conversion, flags=0)
    size = (15 + (8 if databytes != "fixed" else width), RECORD_SIZE_REMOTE,
            RECORD_SIZE_ERROR)[kind]
    structure = channel(KINDS[kind], 8, 8 * (size - 8), data_type=DT_BYTES,
                        members=chain(members(kind, databytes, width, sd_target)))
    # cg_flags bit 1 bus event, bit 2 plain bus event (table 31); path separator '.'.
    data = struct.pack("<QQHH4xII", record_id, len(frames), 0b110, ord("."), size, 0)
    return Block("CG", [0, chain([time, structure]), text_block(KINDS[kind]), source_block(), 0,
                        0], data), size


def vlsd_group(record_id, total):
    """A VLSD CG (section 5.14.3, cg_flags bit 0): its records are a u32 length and bytes;
    cg_data_bytes holds the sum of their bytes (4 + length each)."""
    data = struct.pack("<QQHH4xII", record_id, 0, 1, 0, total & 0xFFFFFFFF, total >> 32)
    return Block("CG", [0, 0, 0, 0, 0, 0], data)


def write(frames, layout="sorted", databytes="fixed", blocks="dt", finalized=True,
          time_ns=False, records_per_block=64, group_per_kind=False):
    """The MDF4 file of `frames` (in file order) and its Layout."""
    if databytes == "vlsdcg" and layout != "unsorted":
        raise ValueError("a VLSD channel group needs record IDs (an unsorted data group)")
    start_ns = min((f.t_ns for f in frames), default=0) // 10**9 * 10**9
    width = 64 if any(len(f.data) > 8 for f in frames) else 8
    kinds = sorted({kind_of(f) for f in frames}) or [0]
    # Sorted: one DG per kind; unsorted: one DG of every kind, record IDs 1, 2, 3 (+ VLSD 4).
    # group_per_kind: unsorted groups (record IDs) one DG per kind too, so that a test has
    # several data groups with reorder queues (the seek tests' late frames).
    plan = [[k] for k in kinds] if layout == "sorted" or group_per_kind else [kinds]
    id_size = 0 if layout == "sorted" else 1
    structure, data_tail, sd_tail, dgs = [], [], [], []
    out = Layout(record_id_size=id_size)
    placed_of = []  # (Block, _Chunk, dg index, is signal data)
    for g, group_kinds in enumerate(plan):
        cgs, records, ids = [], [], {}
        vlsd_id = len(KINDS) + 1
        sd_records, vlsd_total = [], 0
        for k in group_kinds:
            ids[KINDS[k]] = k + 1 if id_size else 0
        if databytes == "vlsdcg":
            ids["VLSD"] = vlsd_id
        for index, f in enumerate(frames):
            k = kind_of(f)
            if k not in group_kinds:
                continue
            prefix = struct.pack("<B", ids[KINDS[k]]) if id_size else b""
            offset = None
            if k == 0 and databytes == "sd":
                offset = sum(4 + len(frames[i].data) for i in sd_records)
                sd_records.append(index)
            elif k == 0 and databytes == "vlsdcg":
                offset = vlsd_total
                entry = struct.pack("<BI", vlsd_id, len(f.data)) + f.data
                records.append((entry, None))
                vlsd_total += 4 + len(f.data)
            records.append((prefix + record_of(f, width, offset, time_ns, start_ns), index))
        signal = None
        if sd_records:
            sd_chunks = split([(struct.pack("<I", len(frames[i].data)) + frames[i].data, i)
                               for i in sd_records], records_per_block)
            signal, sd_blocks = data_blocks(sd_chunks, "SD", blocks, 0)
            sd_tail += list_blocks(signal) + [b for b, _ in sd_blocks]
            placed_of += [(b, c, g, True) for b, c in sd_blocks]
        for k in group_kinds:
            mine = [f for f in frames if kind_of(f) == k]
            cg, size = channel_group(k, ids[KINDS[k]], mine, databytes, width, time_ns, signal)
            cgs.append((cg, size))
        if databytes == "vlsdcg":
            vlsd = vlsd_group(vlsd_id, vlsd_total)
            cgs.append((vlsd, 0))
            for cg, _ in cgs[:-1]:  # the DataBytes CN's data link is the VLSD CG
                for cn in walk_members(cg):
                    if cn.links[5] is None:
                        cn.links[5] = vlsd
        columns = cgs[0][1] if len(cgs) == 1 else 0
        chunks = split(records, records_per_block)
        head, blocks_of = data_blocks(chunks, "DT", blocks, columns) if records else (0, [])
        data_tail += list_blocks(head) + [b for b, _ in blocks_of]
        placed_of += [(b, c, g, False) for b, c in blocks_of]
        dg = Block("DG", [0, chain([cg for cg, _ in cgs]), head, 0], struct.pack("<B7x", id_size))
        dgs.append(dg)
        structure += [dg] + [cg for cg, _ in cgs]
        out.groups.append(ids)
    # HD (section 5.4): links DG, FH, CH, AT, EV, MD; start time (ns), no time zone.
    fh = Block("FH", [0, 0], struct.pack("<QhhB3x", start_ns, 0, 0, 0))
    hd = Block("HD", [chain(dgs), fh, 0, 0, 0, 0], struct.pack("<QhhBBBxdd", start_ns, 0, 0, 0, 0,
                                                                0, 0.0, 0.0))
    ordered = [hd, fh] + expand(structure) + sd_tail + data_tail
    if not finalized:
        # The last DT block's length is never written (id_unfin_flags bit 2): it must be the
        # block at the highest offset, and its data runs to the end of the file.
        last = ordered[-1]
        if last.id != "DT":
            raise ValueError("an unfinalized file's last block must be a DT block")
        last.length = 24
    return serialize(ordered, finalized, placed_of, out)


def walk_members(cg):
    """The CN blocks of a CG, the structure's members too."""
    todo, found = [cg.links[1]], []
    while todo:
        cn = todo.pop()
        while isinstance(cn, Block):
            found.append(cn)
            if isinstance(cn.links[1], Block):
                todo.append(cn.links[1])
            cn = cn.links[0]
    return found


def list_blocks(head):
    """The DL and HL blocks above the data blocks of a data link (HL first)."""
    if isinstance(head, Block) and head.id == "HL":
        return [head, head.links[0]]
    return [head] if isinstance(head, Block) and head.id == "DL" else []


def expand(blocks):
    """`blocks` and every block they link to, each once, in a depth-first order."""
    out, seen = [], set()

    def visit(b):
        if not isinstance(b, Block) or id(b) in seen or b.id in ("DT", "DZ", "SD", "DL", "HL"):
            return
        seen.add(id(b))
        out.append(b)
        for link in b.links:
            visit(link)
    for b in blocks:
        visit(b)
    return out


def serialize(ordered, finalized, placed_of, layout):
    """Offsets for every block (8-aligned after the 64-byte ID block), then the bytes."""
    position = 64
    for b in ordered:
        b.offset = position
        position += b.size() + (-b.size() % 8)
    # ID block (section 5.3): file id, version text, program, version number at 28,
    # id_unfin_flags at 60.
    flags = 0 if finalized else UNFIN_CYCLE_COUNTERS | UNFIN_LAST_DT_LENGTH | UNFIN_VLSD_CG_BYTES
    out = bytearray(struct.pack("<8s8s8s4xH30xHH", b"MDF     " if finalized else b"UnFinMF ",
                                b"4.11    ", b"mdf4wr  ", 411, flags, 0))
    for b in ordered:
        out += b"\0" * (b.offset - len(out)) + b.encode()  # no padding after the last one
    for block, chunk, group, signal in placed_of:
        head = 24 + (24 if block.id == "DZ" else 0)
        placed = Placed(block.offset, block.id, group, length=block.size())
        for p, n, index in chunk.entries:
            placed.records.append((block.offset + head + p, n, index))
            if index is not None:
                placed.frames.append(index)
        (layout.signal_blocks if signal else layout.data_blocks).append(placed)
    layout.lists = [b.offset for b in ordered if b.id in ("DL", "HL")]
    layout.size = len(out)
    return bytes(out), layout


def frames_from_candump(path):
    """The frames of a candump log, read by Debian's python3-can (CanutilsLogReader);
    BusChannel numbers the interfaces 1, 2, ... in the order they first appear."""
    import io

    import can  # imported here: the writer itself needs only the standard library

    with open(path, encoding="ascii") as f:
        lines = io.StringIO("".join(line for line in f if line.startswith("(")))
    buses, frames = {}, []
    for m in can.CanutilsLogReader(lines):
        bus = buses.setdefault(m.channel, len(buses) + 1)
        frames.append(Frame(t_ns=round(m.timestamp * 1e6) * 1000, bus=bus,
                            id=0 if m.is_error_frame else m.arbitration_id,
                            extended=m.is_extended_id and not m.is_error_frame, fd=m.is_fd,
                            brs=m.bitrate_switch, esi=m.error_state_indicator,
                            remote=m.is_remote_frame, error=m.is_error_frame,
                            data=b"" if m.is_remote_frame or m.is_error_frame else bytes(m.data),
                            dlc=m.dlc))
    return frames, buses


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--variant", choices=sorted(VARIANTS))
    p.add_argument("--frames-from", metavar="CANDUMP_LOG")
    p.add_argument("--first", type=int, default=0, help="only the first N frames")
    p.add_argument("--records-per-block", type=int, default=64)
    p.add_argument("--group-per-kind", action="store_true",
                   help="one data group per frame kind (data, remote, error) also when unsorted")
    p.add_argument("--list", action="store_true", help="print the variant names")
    p.add_argument("out", nargs="?")
    a = p.parse_args()
    if a.list:
        print("\n".join(VARIANTS))
        return 0
    if not (a.variant and a.frames_from and a.out):
        p.error("--variant, --frames-from and OUT are needed")
    frames, _ = frames_from_candump(a.frames_from)
    if a.first:
        frames = frames[:a.first]
    data, _ = write(frames, records_per_block=a.records_per_block,
                    group_per_kind=a.group_per_kind, **VARIANTS[a.variant])
    with open(a.out, "wb") as f:
        f.write(data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
