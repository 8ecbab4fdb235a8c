#!/usr/bin/python3
"""Soak part b: a damaged copy of a clean CAN log, with the damage it holds.

    damage_log.py FORMAT MODE CLEAN OUT SEED      FORMAT: candump | asc | trc
                                                  MODE: flip | truncate | shuffle

Prints `reference=FILE lost=K malformed=M`: a reader must read from OUT the frames it
reads from FILE (the clean log, or for truncate its whole lines before the cut, written
to OUT.prefix) less K, and count M malformed records more than in FILE.

- flip: a tenth of the frame lines (at least one) get a byte that is not hex where their
  syntax wants hex (candump: the '#' between ID and data; ASC and TRC: a data byte or the
  DLC), so each is a malformed record and none a frame.
- truncate: the file is cut in the middle of a frame line chosen at random: the frames
  before it are read (OUT.prefix holds those lines), the part line is malformed.
- shuffle: the frame lines are put in a random order among themselves (the header and
  other lines stay where they are): every frame is still read, none is malformed.
"""

import random
import re
import sys

# A line that holds one frame, per format; group "bad" is the span that flip makes not hex.
FRAME = {
    # (1436509052.249713) can0 09F8027F#FF7CDFBFFF (candump -l; -L alike)
    "candump": re.compile(rb"^\(\d+\.\d+\) \S+ [0-9A-Fa-f]+(?P<bad>#)"),
    # 3.098426 1  18EBFF00x  Rx d 8 01 A0 ... (classic data frames with data)
    "asc": re.compile(rb"^\s*\d+\.\d+\s+\d+\s+[0-9A-Fa-f]+x?\s+[RT]x\s+d\s+[1-8]\s+(?P<bad>[0-9A-Fa-f]{2})\b"),
    # 5  1.950 DT 1 0123 Rx 05 12 ... (TRC 2.x, columns N,O,T,B,I,d,L,D): the DLC
    "trc": re.compile(rb"^\s*\d+\s+\d+\.\d+\s+(DT|FD)\s+\d+\s+[0-9A-Fa-f]+\s+[RT]x\s+(?P<bad>[0-9A-Fa-f]{2})\b"),
}


def main():
    fmt, mode, clean, out, seed = sys.argv[1:6]
    rng = random.Random(int(seed))
    with open(clean, "rb") as f:
        lines = f.read().splitlines(keepends=True)
    if lines and not lines[-1].endswith(b"\n"):
        lines[-1] += b"\n"  # a last line moved by shuffle must not join the next one
    pattern = FRAME[fmt]
    frames = [i for i, line in enumerate(lines) if pattern.match(line)]
    if not frames:
        sys.exit(f"damage_log.py: no {fmt} frame line in {clean}")
    if mode == "flip":
        hit = set(rng.sample(frames, max(1, len(frames) // 10)))
        for i in hit:
            m = pattern.match(lines[i])
            bad = b"@" if fmt == "candump" else b"ZZ"
            lines[i] = lines[i][: m.start("bad")] + bad + lines[i][m.end("bad") :]
        data, reference, expect = b"".join(lines), clean, (len(hit), len(hit))
    elif mode == "truncate":
        cut = rng.choice(frames[1:] or frames)  # a reference with at least one frame
        # Inside the frame's syntax, after its first field (a line of blanks is a blank
        # line) and before its first data byte: never a whole frame.
        first_field = re.match(rb"\s*\S+", lines[cut]).end()
        keep = rng.randint(first_field, pattern.match(lines[cut]).start("bad"))
        reference = out + ".prefix"
        with open(reference, "wb") as f:
            f.write(b"".join(lines[:cut]))
        data, expect = b"".join(lines[:cut]) + lines[cut][:keep], (0, 1)
    elif mode == "shuffle":
        moved = [lines[i] for i in frames]
        rng.shuffle(moved)
        for i, line in zip(frames, moved):
            lines[i] = line
        data, reference, expect = b"".join(lines), clean, (0, 0)
    else:
        sys.exit(f"damage_log.py: unknown mode {mode}")
    with open(out, "wb") as f:
        f.write(data)
    print(f"reference={reference} lost={expect[0]} malformed={expect[1]}")


if __name__ == "__main__":
    main()
