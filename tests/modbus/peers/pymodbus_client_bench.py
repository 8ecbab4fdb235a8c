#!/usr/bin/python3
"""The peer of Fovea's Modbus poll benchmark: Debian's pymodbus synchronous TCP client on
one persistent connection, reading `count` holding registers as fast as it can.

usage: pymodbus_client_bench.py PORT COUNT SECONDS
prints: "polls N seconds S median_us M" (M: the median time of one read)
"""

import logging
import statistics
import sys
import time

from pymodbus.client import ModbusTcpClient


def main():
    port, count, seconds = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
    logging.disable(logging.CRITICAL)
    client = ModbusTcpClient("127.0.0.1", port=port)
    if not client.connect():
        print("error: cannot connect", file=sys.stderr)
        return 1
    client.read_holding_registers(0, count, slave=1)  # warm up
    latencies = []
    start = time.perf_counter()
    end = start + seconds
    now = start
    while now < end:
        t0 = time.perf_counter()
        rr = client.read_holding_registers(0, count, slave=1)
        now = time.perf_counter()
        if rr.isError() or len(rr.registers) != count:
            print(f"error: bad reply {rr}", file=sys.stderr)
            return 1
        latencies.append(now - t0)
    client.close()
    print(f"polls {len(latencies)} seconds {now - start:.6f} median_us {statistics.median(latencies) * 1e6:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
