#!/usr/bin/python3
# Written here (not copied): the items and focused intervals that `fovea explore` must
# give for canboat__candumpSample3.txt with --signals rate --rate 10Hz --brush
# "range(rate, -1, -0.002)", worked out without fovea: NMEA 2000 PGN 127251 (rate of
# turn) read straight from the frames (bytes 1..4, signed little-endian, 3.125e-8
# rad/s, canboat's DBC), a grid time every 100 ms from the first one at or after the
# first rate sample to the log's last frame, each taking the last rate sample at or
# before it. Run by hand: python3 intervals_by_hand.py LOG OUT_ITEMS OUT_INTERVALS.
import sys

log, items_out, intervals_out = sys.argv[1:4]
samples = []  # (microseconds, rad/s)
last_us = None
for line in open(log):
    if not line.startswith("("):
        continue
    stamp, _iface, frame = line.split()
    sec, usec = stamp.strip("()").split(".")
    t = int(sec) * 1_000_000 + int(usec)
    last_us = t
    can_id, data = frame.split("#")
    pgn = (int(can_id, 16) >> 8) & 0x3FFFF
    if pgn == 127251:
        raw = int.from_bytes(bytes.fromhex(data)[1:5], "little", signed=True)
        samples.append((t, raw * 3.125e-8))

period = 100_000
grid = -(-samples[0][0] // period) * period
items = []
k = 0
while grid <= last_us:
    while k + 1 < len(samples) and samples[k + 1][0] <= grid:
        k += 1
    value = samples[k][1]
    items.append((grid, 1 if -1 <= value <= -0.002 else 0))
    grid += period

def seconds(us):
    return f"{us // 1_000_000}.{us % 1_000_000:06d}"

with open(items_out, "w") as f:
    f.write("time,doi\n")
    for t, doi in items:
        f.write(f"{seconds(t)},{doi}\n")
with open(intervals_out, "w") as f:
    f.write("from,to,doi_max\n")
    i = 0
    while i < len(items):
        if items[i][1] == 0:
            i += 1
            continue
        j = i
        while j + 1 < len(items) and items[j + 1][1] > 0:
            j += 1
        f.write(f"{seconds(items[i][0])},{seconds(items[j][0])},1\n")
        i = j + 1
