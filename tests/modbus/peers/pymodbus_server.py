#!/usr/bin/python3
"""A Modbus server for Fovea's tests, made with Debian's python3-pymodbus (3.0).

TCP:  pymodbus_server.py --tcp PORT [--ready FILE]   (PORT 0: the kernel picks one)
RTU:  pymodbus_server.py --rtu /dev/pts/N [--baud 19200] [--parity N] [--ready FILE]

Serves unit 1 (every unit id over TCP) with fixed, recognisable contents:
  holding 0..9      100 + 11*i            (uint16)
  holding 10..11    float32 12.5, big-endian word order (0x4148, 0x0000)
  holding 12..13    int32 -123456 (big-endian word order)
  holding 20        a counter, +1 every 50 ms (shows that values are live)
  holding 100..109  5000 + i, answered only after --slow seconds (a slow block)
  input 0           int16 -1234  (so scale 0.1 gives -123.4)
  input 1..9        30000 + i
  coils             i % 3 == 0;   discrete inputs  i % 2 == 0
Writes it receives are applied and counted on stderr.
When ready it writes "ready PORT" (TCP) or "ready" (RTU) to --ready, then runs until killed.
"""

import argparse
import asyncio
import logging
import struct
import sys
import time

from pymodbus.datastore import (ModbusSequentialDataBlock, ModbusServerContext,
                                ModbusSlaveContext)
from pymodbus.server.async_io import ModbusSerialServer, ModbusTcpServer
from pymodbus.transaction import ModbusRtuFramer, ModbusSocketFramer

SIZE = 200


class SlowBlock(ModbusSequentialDataBlock):
    """Holding registers whose block at 100..109 answers late."""

    def __init__(self, values, slow):
        super().__init__(0, values)
        self.slow = slow

    def getValues(self, address, count=1):  # noqa: N802 (pymodbus' name)
        if self.slow > 0 and address >= 100:
            time.sleep(self.slow)  # blocks the event loop: the reply really is late
        return super().getValues(address, count)


def holding_values():
    hr = [0] * SIZE
    for i in range(10):
        hr[i] = 100 + 11 * i
    hr[10], hr[11] = struct.unpack(">HH", struct.pack(">f", 12.5))
    hr[12], hr[13] = struct.unpack(">HH", struct.pack(">i", -123456))
    for i in range(10):
        hr[100 + i] = 5000 + i
    return hr


def input_values():
    ir = [0] * SIZE
    ir[0] = struct.unpack(">H", struct.pack(">h", -1234))[0]
    for i in range(1, 10):
        ir[i] = 30000 + i
    return ir


async def count_up(block):
    while True:
        await asyncio.sleep(0.05)
        value = (block.getValues(20, 1)[0] + 1) & 0xFFFF
        block.setValues(20, [value])


async def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tcp", type=int)
    ap.add_argument("--rtu")
    ap.add_argument("--baud", type=int, default=19200)
    # Parity none: pyserial cannot re-apply termios with parity on a pty (EINVAL).
    ap.add_argument("--parity", default="N", choices=["N", "E", "O"])
    ap.add_argument("--ready")
    ap.add_argument("--slow", type=float, default=0.0)
    args = ap.parse_args()
    logging.disable(logging.CRITICAL)  # pymodbus logs every closed connection as an error

    holding = SlowBlock(holding_values(), args.slow)
    slave = ModbusSlaveContext(
        co=ModbusSequentialDataBlock(0, [i % 3 == 0 for i in range(SIZE)]),
        di=ModbusSequentialDataBlock(0, [i % 2 == 0 for i in range(SIZE)]),
        hr=holding,
        ir=ModbusSequentialDataBlock(0, input_values()),
        zero_mode=True)  # address 0 is register 0, as on the wire
    context = ModbusServerContext(slaves=slave, single=True)
    asyncio.ensure_future(count_up(holding))

    if args.tcp is not None:
        server = ModbusTcpServer(context, ModbusSocketFramer, None, ("127.0.0.1", args.tcp),
                                 allow_reuse_address=True)
        task = asyncio.ensure_future(server.serve_forever())
        await server.serving
        port = server.server.sockets[0].getsockname()[1]
        ready = f"ready {port}\n"
    else:
        server = ModbusSerialServer(context, ModbusRtuFramer, port=args.rtu, baudrate=args.baud,
                                    parity=args.parity, stopbits=1, bytesize=8, timeout=0.005)
        await server.start()
        task = asyncio.ensure_future(server.serve_forever())
        ready = "ready\n"
    if args.ready:
        with open(args.ready + ".tmp", "w") as f:
            f.write(ready)
        import os
        os.rename(args.ready + ".tmp", args.ready)
    sys.stdout.write(ready)
    sys.stdout.flush()
    await task


if __name__ == "__main__":
    asyncio.run(main())
