#!/usr/bin/python3
"""Soak part b for MDF4: a damaged MDF4 file, with the damage it holds.

    damage_mdf4.py clean MODE CANDUMP OUT           the undamaged file of MODE's variant
    damage_mdf4.py MODE CANDUMP OUT SEED            MODE: see below

No packaged reader knows MDF4 (python-can 4.1 has no MDF4 module, asammdf is not in
Debian 12), so the second reader is the writer: tests/support/mdf4_writer.py writes the
candump log's frames (read by python-can) and says where every data block and record
went, so the damage lands where this script says and the frames it costs are known.
Blocks of 64 frames, as the BLF part's containers.

Prints `container=OFFSET lost_min=L lost_max=K malformed=M exact=0|1 written=N checksum=0|1` (as
damage_blf.py): a reader must read from OUT the frames it reads from the clean file
(N frames written) less L to K,
count M malformed records more than in FILE (at least M when exact=0), and report one at
byte OFFSET (-1: nothing to report).

- block_id (sorted, DL of DT blocks): one DT block's id gets a wrong letter ("##DH"): it
  is reported at its offset, its frames are lost and the blocks after it are read.
  Exact: 1 malformed.
- deflate (sorted, HL + DL of DZ blocks, deflate): one bit of a DZ block's deflate data
  flipped: reported at the DZ block's offset. When inflate stops at the damage the
  records before it are read (0 lost at best); the records from there to the end of the
  data group at worst (the stream ends there); at least 1 malformed. When the data
  inflates whole and only the Adler-32 check fails (Python's zlib says so), nothing says
  which bytes are wrong: exactly the block's frames are lost, the blocks after it are
  read, 1 malformed (exact).
- truncate (sorted, one DT block, finalized): the file cut inside a record: every record
  before it read, the cut reported at that record's offset; at least 1 malformed (the
  DT block's length is longer than the file, and the part record).
- cut_unfinalized (unsorted with a VLSD channel group, "UnFinMF ", the DT block's length
  never written, as CANedge loggers leave a file at power loss): cut inside a record: the
  frames whose records are whole before it are read, the cut is reported at the record's
  offset. Exact: 1 malformed.
- record_id (unsorted, one DT): one record's ID made one no channel group has: the rest
  of the data group cannot be read (its records have no known size): reported at that
  record, the frames from it on lost. Exact: 1 malformed.
- length (sorted, one DT): a tenth of the records get a DataLength of 65..255 (a CAN FD
  frame has at most 64 bytes): each is malformed and its frame lost. Exact.
"""

import os
import random
import sys
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import mdf4_writer  # noqa: E402

FRAMES_PER_BLOCK = 64
VARIANT = {
    "block_id": "sorted-dl",
    "deflate": "sorted-dz",
    "truncate": "sorted-dt",
    "cut_unfinalized": "unfinalized",
    "record_id": "unsorted-dt",
    "length": "sorted-dt",
}
DATA_LENGTH_AT = 14  # the DataLength byte in a CAN_DataFrame record (mdf4_writer.record_of)


def write(mode, candump):
    frames, _ = mdf4_writer.frames_from_candump(candump)
    # Data frames only, so each variant has one data group (the BLF part's frames too).
    frames = [f for f in frames if not (f.remote or f.error)]
    data, layout = mdf4_writer.write(frames, records_per_block=FRAMES_PER_BLOCK,
                                     **mdf4_writer.VARIANTS[VARIANT[mode]])
    return bytearray(data), layout, len(frames)


def records(layout):
    """Every record of the data blocks: (file offset, length, frame index or None)."""
    return [r for b in layout.data_blocks for r in b.records]


def inflate_fails(data, block):
    """How a DZ block's damaged deflate data ends: 'checksum' when it inflates whole and
    only the Adler-32 check fails, 'stops' when inflate stops before the end, '' if not."""
    head = block.offset + 24
    original, stored = int.from_bytes(data[head + 8:head + 16], "little"), \
        int.from_bytes(data[head + 16:head + 24], "little")
    inflate = zlib.decompressobj()
    try:
        out = inflate.decompress(bytes(data[head + 24:head + 24 + stored]), original)
        if not inflate.eof and inflate.unconsumed_tail:
            inflate.decompress(inflate.unconsumed_tail, 1)
    except zlib.error as e:
        return "checksum" if "incorrect data check" in str(e) else "stops"
    return "" if len(out) == original and inflate.eof else "stops"


def damage(mode, data, layout, total, rng):
    """Damages `data` in place; returns (offset, lost_min, lost_max, malformed, exact[,
    checksum: 1 when only the Adler-32 check can tell])."""
    blocks = layout.data_blocks
    if mode == "block_id":
        k = rng.randrange(len(blocks) - 1)  # a whole block, not the last
        data[blocks[k].offset + 3] ^= 0x1C  # "##DT" -> "##DH": an id no data list may hold
        return blocks[k].offset, len(blocks[k].frames), len(blocks[k].frames), 1, 1
    if mode == "deflate":
        k = rng.randrange(len(blocks) - 1)
        b = blocks[k]
        # Past the DZ header and zlib's 2-byte header, so the damage is in the deflate data.
        start, end = b.offset + 48 + 2, b.offset + b.length
        data[rng.randrange(start, end)] ^= 1 << rng.randrange(8)
        if inflate_fails(data, b) == "checksum":
            return b.offset, len(b.frames), len(b.frames), 1, 1, 1
        return b.offset, 0, sum(len(x.frames) for x in blocks[k:]), 1, 0, 0
    every = records(layout)
    if mode in ("truncate", "cut_unfinalized"):
        r = rng.randrange(len(every))
        at, size, _ = every[r]
        cut = at + rng.randrange(1, size)
        del data[cut:]
        read = sum(1 for a, n, i in every if i is not None and a + n <= cut)
        exact = 1 if mode == "cut_unfinalized" else 0
        return at, total - read, total - read, 1, exact
    if mode == "record_id":
        r = rng.randrange(len(every))
        at, _, _ = every[r]
        data[at] = 0xEE  # record IDs 1..4 are written
        read = sum(1 for a, n, i in every[:r] if i is not None)
        return at, total - read, total - read, 1, 1
    if mode == "length":
        chosen = sorted(rng.sample(range(len(every)), max(1, len(every) // 10)))
        for r in chosen:
            data[every[r][0] + DATA_LENGTH_AT] = rng.randrange(65, 256)
        n = len(chosen)
        return every[chosen[0]][0], n, n, n, 1
    sys.exit(f"damage_mdf4.py: unknown mode {mode}")


def main():
    if sys.argv[1] == "clean":
        mode, candump, out = sys.argv[2:5]
        data, _, _ = write(mode, candump)
        with open(out, "wb") as f:
            f.write(data)
        return
    mode, candump, out, seed = sys.argv[1:5]
    if mode not in VARIANT:
        sys.exit(f"damage_mdf4.py: unknown mode {mode}")
    data, layout, total = write(mode, candump)
    at, lost_min, lost_max, malformed, exact, *checksum = damage(mode, data, layout, total,
                                                                 random.Random(int(seed)))
    with open(out, "wb") as f:
        f.write(data)
    print(f"container={at} lost_min={lost_min} lost_max={lost_max} "
          f"malformed={malformed} exact={exact} written={total} checksum={checksum[0] if checksum else 0}")


if __name__ == "__main__":
    main()
