#!/usr/bin/python3
"""Soak part b for BLF: a damaged BLF log, with the damage it holds.

    damage_blf.py clean CANDUMP OUT                 writes OUT (BLF) from a real candump log
    damage_blf.py MODE CLEAN OUT SEED               MODE: header | zlib | truncate | shuffle

python-can (Debian's python3-can) writes the clean file and is the second reader: its
BLF module's structures (can.io.blf) find the log containers, so the damage lands where
this script says, and its reader counts the frames of each container. The clean file's
containers hold 64 classic frames each (python-can cuts containers every
max_container_size bytes, here 64 objects of 48 bytes, so no object spans two).

Prints `reference=FILE container=OFFSET lost_min=L lost_max=K malformed=M exact=0|1`: a
reader must read from OUT the frames it reads from FILE less L to K, count M malformed
records more than in FILE (at least M when exact=0), and report one at byte OFFSET, the
damaged container (OFFSET -1: nothing to report).

- header: the signature of one container ("LOBJ") gets a wrong byte: that container is
  refused at its offset and its 64 frames are lost; the reader finds the next container.
  Exact: 64 lost, 1 malformed.
- zlib: one bit of a container's deflate data is flipped: the container is reported at
  its offset. When inflate stops at the damage, the frames before it are read: 0 to 64
  are lost. When the stream inflates to its end and zlib's Adler-32 check fails there
  (Python's zlib says which, inflating as the reader does, at most the header's size),
  nothing says which bytes are wrong, so all 64 are lost. At least 1 is malformed
  (garbled objects, and the dropped ones, count too).
- truncate: the file is cut inside one container, after its header: the containers
  before it are read whole, that one is reported at its offset, the rest is gone.
  lost: the frames from that container on, less what is read of the cut one; at least
  1 malformed (the cut, and what inflate and the last object say of it).
- shuffle: the containers are put in a random order: every frame is still read, none is
  malformed (each container is whole; the file header's count is not checked).
"""

import io
import random
import sys
import zlib

import can
import can.io.blf as blf

FRAMES_PER_CONTAINER = 64
OBJECT_SIZE = blf.OBJ_HEADER_BASE_STRUCT.size + blf.OBJ_HEADER_V1_STRUCT.size + blf.CAN_MSG_STRUCT.size


def write_clean(candump, out):
    """OUT from the candump log CANDUMP, containers of exactly 64 classic frames."""
    # python-can's candump reader takes frame lines only, not the log's "#" comments.
    with open(candump, encoding="ascii") as f:
        lines = io.StringIO("".join(line for line in f if line.startswith("(")))
    frames = [m for m in can.CanutilsLogReader(lines) if not m.is_error_frame and not m.is_fd]
    writer = can.BLFWriter(out)
    writer.max_container_size = FRAMES_PER_CONTAINER * OBJECT_SIZE
    for m in frames:
        writer.on_message_received(m)
    writer.stop()


def containers(data):
    """(offset, size with padding) of every top-level object, all log containers."""
    header_size = blf.FILE_HEADER_STRUCT.unpack_from(data, 0)[1]
    at, found = header_size, []
    while at + blf.OBJ_HEADER_BASE_STRUCT.size <= len(data):
        signature, _, _, size, kind = blf.OBJ_HEADER_BASE_STRUCT.unpack_from(data, at)
        if signature != b"LOBJ" or kind != blf.LOG_CONTAINER:
            sys.exit(f"damage_blf.py: no log container at byte {at}")
        found.append((at, size + size % 4))
        at += size + size % 4
    return header_size, found


def frames_in(data, header_size, container):
    """Frames python-can reads from the file header and this one container."""
    at, size = container
    return sum(1 for _ in can.BLFReader(io.BytesIO(data[:header_size] + data[at : at + size])))


def checksum_fails(data, at):
    """Whether the container at `at` inflates to its end and fails its Adler-32 check."""
    data_at = at + blf.OBJ_HEADER_BASE_STRUCT.size
    _, uncompressed = blf.LOG_CONTAINER_STRUCT.unpack_from(data, data_at)
    end = at + blf.OBJ_HEADER_BASE_STRUCT.unpack_from(data, at)[3]  # the object, no padding
    stream = bytes(data[data_at + blf.LOG_CONTAINER_STRUCT.size : end])
    inflate = zlib.decompressobj()
    try:
        inflate.decompress(stream, uncompressed)
        # Python stops at the length; zlib's inflate() goes on to the check when the
        # stream ends there (which a further call of no more than 1 byte reaches).
        if not inflate.eof and inflate.unconsumed_tail:
            inflate.decompress(inflate.unconsumed_tail, 1)
    except zlib.error as e:
        return "incorrect data check" in str(e)
    return False


def main():
    if sys.argv[1] == "clean":
        write_clean(sys.argv[2], sys.argv[3])
        return
    mode, clean, out, seed = sys.argv[1:5]
    rng = random.Random(int(seed))
    with open(clean, "rb") as f:
        data = bytearray(f.read())
    header_size, found = containers(data)
    counts = [frames_in(bytes(data), header_size, c) for c in found]
    if len(found) < 3:
        sys.exit(f"damage_blf.py: {clean} has fewer than 3 containers")
    # A whole container (not the last, which may hold fewer frames).
    k = rng.randrange(0, len(found) - 1)
    at, size = found[k]
    data_at = at + blf.OBJ_HEADER_BASE_STRUCT.size + blf.LOG_CONTAINER_STRUCT.size
    if mode == "header":
        data[at + rng.randrange(4)] ^= 0x20  # 'LOBJ' -> 'lOBJ', 'LoBJ', ...
        lost_min, lost_max, malformed, exact = counts[k], counts[k], 1, 1
    elif mode == "zlib":
        # Past zlib's 2-byte header, so the stream starts as deflate and then breaks.
        data[rng.randrange(data_at + 2, at + size - size % 4)] ^= 1 << rng.randrange(8)
        lost_min, lost_max, malformed, exact = 0, counts[k], 1, 0
        if checksum_fails(data, at):
            lost_min = counts[k]
    elif mode == "truncate":
        cut = rng.randrange(data_at + 1, at + size - size % 4)
        data = data[:cut]
        after = sum(counts[k + 1 :])
        lost_min, lost_max, malformed, exact = after, counts[k] + after, 1, 0
    elif mode == "shuffle":
        order = list(range(len(found)))
        while order == sorted(order):
            rng.shuffle(order)
        body = b"".join(bytes(data[found[i][0] : found[i][0] + found[i][1]]) for i in order)
        data = data[: found[0][0]] + body
        lost_min, lost_max, malformed, exact = 0, 0, 0, 1
        at = -1  # nothing to report
    else:
        sys.exit(f"damage_blf.py: unknown mode {mode}")
    with open(out, "wb") as f:
        f.write(data)
    print(
        f"reference={clean} container={at} lost_min={lost_min} lost_max={lost_max} "
        f"malformed={malformed} exact={exact}"
    )


if __name__ == "__main__":
    main()
