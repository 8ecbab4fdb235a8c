#!/usr/bin/python3
"""Soak part c: Modbus faults against Debian's pymodbus server on loopback.

  modbus_faults.py FOVEA SERVER_SCRIPT WORK SECONDS

Two pymodbus servers (tests/modbus/peers/pymodbus_server.py) and one `fovea run
--headless --samples` that polls both, every 500 ms:
  - device "direct" talks to server A itself: A is killed with SIGKILL and restarted on
    its port, or stopped with SIGSTOP (the kernel still accepts and ACKs, nothing answers:
    half-open TCP) and continued;
  - device "proxied" talks to server B through a proxy here (stdlib sockets) that
    forwards whole Modbus TCP frames (MBAP, Modbus Messaging on TCP/IP Implementation
    Guide V1.0b section 3.1.3) and can instead delay replies past the response timeout,
    accept and never answer, answer with an exception code itself, or garble the reply.
A schedule of faults, one at a time with Good time between them, runs for SECONDS; then
every fault is judged on the samples of its device's signal: the qualities the docs
promise (docs/project-file.md, "Data quality of Modbus values") must appear in order
within the fault, the first one within one poll period (plus the response timeout when
only a missed reply can show the fault), and a
Good sample must follow within the recovery window, in the same Fovea process. A
non-Good sample outside every fault window is unexpected.

The schedule as it ran goes to WORK/faults.tsv. Prints the figures as TSV rows `figure
value goal unit pass` on stdout; the details of every fault that was not detected or did
not recover go to stderr.
"""

import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

PERIOD = 0.5             # poll period of both devices
RESPONSE_TIMEOUT = 0.2   # response_timeout of both devices
FAULT_SECONDS = 3.0      # how long each fault lasts
GAP_SECONDS = 3.0        # Good time after each fault: the recovery window
# Detection latency, in poll periods from the fault's start to the first promised quality,
# less the response timeout for a fault that only a missed reply can show: at most one
# period (the next poll sees it), plus a tenth for scheduling on a shared machine.
LATENCY_GOAL = 1.1

MISSED = ["uncertain/last_usable", "bad/no_communication"]  # uncertain_after 1, bad_after 2
# fault kind -> (device, the qualities the docs promise, in order)
FAULTS = {
    "kill": ("direct", ["bad/no_communication"]),   # a lost connection
    "sigstop": ("direct", MISSED),                  # half-open: accepted, never answered
    "slow": ("proxied", MISSED),                    # replies after 2 response timeouts
    "hold": ("proxied", MISSED),                    # a socket that accepts, never answers
    "exception02": ("proxied", ["bad/configuration_error"]),  # illegal data address
    "exception06": ("proxied", ["uncertain/transient"]),      # server device busy
    "exception04": ("proxied", ["bad/device_failure"]),       # server device failure
    "exception0B": ("proxied", ["bad/no_communication"]),     # gateway target failed
    "garbage": ("proxied", ["bad/device_failure"]),  # a reply that does not match
}
SIGNAL = {"direct": "direct_hr0", "proxied": "proxied_hr0"}

PROJECT = """[project]
name = "Modbus fault soak"
{devices}"""
DEVICE = """
[[device]]
name = "{name}"
kind = "modbus-tcp"
host = "127.0.0.1"
port = {port}
unit = 1
connect_timeout = "200ms"
response_timeout = "200ms"
uncertain_after = 1
bad_after = 2
backoff_min = "100ms"
backoff_max = "1s"

[[device.poll]]
name = "fast"
period = "500ms"

[[device.poll.register]]
signal = "{name}_hr"
count = 4
table = "holding"
address = 0
type = "uint16"
"""


def read_exactly(sock, n):
    data = b""
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionError("closed")
        data += chunk
    return data


def read_frame(sock):
    """One Modbus TCP frame: the MBAP header's length field counts the unit id and PDU."""
    header = read_exactly(sock, 7)
    length = struct.unpack(">H", header[4:6])[0]
    return header + read_exactly(sock, length - 1)


class Proxy:
    """Forwards Modbus TCP frames to UPSTREAM; `mode` says what to do instead."""

    def __init__(self, upstream_port):
        self.upstream_port = upstream_port
        self.mode = "pass"
        self.garbles = 0
        self.listener = socket.socket()
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(16)
        self.port = self.listener.getsockname()[1]
        threading.Thread(target=self.accept_loop, daemon=True).start()

    def accept_loop(self):
        while True:
            client, _ = self.listener.accept()
            threading.Thread(target=self.serve, args=(client,), daemon=True).start()

    def serve(self, client):
        try:
            upstream = socket.create_connection(("127.0.0.1", self.upstream_port), timeout=5)
        except OSError:
            client.close()
            return
        try:
            while True:
                request = read_frame(client)
                reply = self.answer(request, upstream)
                if reply is not None:
                    client.sendall(reply)
        except OSError:
            pass
        finally:
            client.close()
            upstream.close()

    def answer(self, request, upstream):
        mode = self.mode
        if mode == "hold":
            return None
        if mode.startswith("exception"):
            # An exception response: function code + 0x80 and the code (spec V1.1b3 s. 7).
            code = int(mode[len("exception"):], 16)
            return request[0:4] + struct.pack(">HBBB", 3, request[6], request[7] | 0x80, code)
        upstream.sendall(request)
        reply = read_frame(upstream)
        if mode == "slow":
            time.sleep(2 * RESPONSE_TIMEOUT)
        elif mode == "garbage":
            reply = self.garble(reply)
        return reply

    def garble(self, reply):
        """A reply that is well framed but does not match its request, four ways in turn."""
        self.garbles += 1
        kind = self.garbles % 4
        if kind == 0:  # another transaction id
            tid = (struct.unpack(">H", reply[0:2])[0] + 1) & 0xFFFF
            return struct.pack(">H", tid) + reply[2:]
        if kind == 1:  # another function code (read input registers for holding)
            return reply[:7] + bytes([4]) + reply[8:]
        if kind == 2:  # a byte count two more than asked, with the bytes
            body = reply[8:] + b"\x00\x00"
            body = bytes([body[0] + 2]) + body[1:]
            return reply[0:4] + struct.pack(">HB", len(body) + 2, reply[6]) + reply[7:8] + body
        return reply + b"\x00\x03"  # bytes after the reply


class Server:
    """A pymodbus_server.py process on PORT (0: any), restartable on the same port."""

    def __init__(self, script, work, name, port=0):
        self.script, self.work, self.name, self.port = script, work, name, port
        self.process = None
        self.start()

    def start(self):
        ready = os.path.join(self.work, self.name + ".ready")
        if os.path.exists(ready):
            os.remove(ready)
        self.process = subprocess.Popen(
            ["/usr/bin/python3", self.script, "--tcp", str(self.port), "--ready", ready],
            stdout=subprocess.DEVNULL, stderr=open(os.path.join(self.work, self.name + ".err"), "a"))
        deadline = time.time() + 30
        while not os.path.exists(ready):
            if time.time() > deadline or self.process.poll() is not None:
                raise RuntimeError(f"pymodbus server {self.name} did not start")
            time.sleep(0.02)
        with open(ready) as f:
            self.port = int(f.read().split()[1])

    def kill(self):
        self.process.kill()
        self.process.wait()


def schedule(seconds):
    """(kind, start offset): every kind in turn, FAULT_SECONDS each with GAP_SECONDS after."""
    kinds = list(FAULTS)
    count = max(len(kinds), int(seconds // (FAULT_SECONDS + GAP_SECONDS)))
    return [(kinds[i % len(kinds)], GAP_SECONDS + i * (FAULT_SECONDS + GAP_SECONDS))
            for i in range(count)]


def inject(kind, server, proxy):
    """Starts fault KIND; returns the function that ends it."""
    if kind == "kill":
        server.kill()
        return server.start
    if kind == "sigstop":
        server.process.send_signal(signal.SIGSTOP)
        return lambda: server.process.send_signal(signal.SIGCONT)
    proxy.mode = kind

    def end():
        proxy.mode = "pass"
    return end


def read_samples(path):
    """signal -> [(time, quality)] from a sample log (adapters/replay/sample_log_format.h)."""
    samples = {name: [] for name in SIGNAL.values()}
    with open(path) as f:
        next(f)
        for line in f:
            fields = line.rstrip("\n").split(",")
            if fields[1] in samples:
                samples[fields[1]].append((float(fields[0]), fields[4]))
    return samples


def judge(faults, samples, log):
    """Rows for the faults [(kind, start, end)] against the samples."""
    detected = recovered = unexpected = 0
    latency_max = recovery_max = 0.0
    windows = {name: [] for name in SIGNAL}
    for kind, start, end in faults:
        device, promised = FAULTS[kind]
        windows[device].append((start, end + GAP_SECONDS))
        rows = [(t, q) for t, q in samples[SIGNAL[device]] if start <= t <= end + GAP_SECONDS]
        during = [(t, q) for t, q in rows if t <= end]
        # The promised qualities in order, the first within one period + timeout.
        found, at = [], []
        for t, q in during:
            if len(found) < len(promised) and q == promised[len(found)]:
                found.append(q)
                at.append(t)
        waited = RESPONSE_TIMEOUT if promised == MISSED else 0.0
        latency = (at[0] - start - waited) / PERIOD if at else None
        if found == promised and latency <= LATENCY_GOAL:
            detected += 1
            latency_max = max(latency_max, latency)
        else:
            seen = sorted(set(q for _, q in during))
            log(f"soak: modbus fault {kind} at {start:.3f}: promised {promised}, saw {seen}"
                f" (first after {latency} periods)")
        good = [t for t, q in rows if t > end and q == "good"]
        if good:
            recovered += 1
            recovery_max = max(recovery_max, good[0] - end)
        else:
            log(f"soak: modbus fault {kind} at {start:.3f}: no good sample within"
                f" {GAP_SECONDS} s after its end")
    for device, signal_name in SIGNAL.items():
        for t, q in samples[signal_name]:
            if q != "good" and not any(a <= t <= b for a, b in windows[device]):
                unexpected += 1
                log(f"soak: modbus {device}: {q} at {t:.3f}, outside every fault")
    n = len(faults)
    return [
        ("modbus_faults_detected", detected, n, "faults", detected == n),
        ("modbus_recoveries", recovered, n, "faults", recovered == n),
        ("modbus_detect_latency_max", f"{latency_max:.2f}", f"<={LATENCY_GOAL:.1f}", "periods",
         latency_max <= LATENCY_GOAL and detected > 0),
        ("modbus_recovery_max", f"{recovery_max:.2f}", "-", "s", None),
        ("modbus_unexpected_qualities", unexpected, 0, "samples", unexpected == 0),
    ]


def main():
    fovea, script, work, seconds = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    os.makedirs(work, exist_ok=True)

    def log(message):
        print(message, file=sys.stderr, flush=True)

    direct = Server(script, work, "direct")
    upstream = Server(script, work, "proxied")
    proxy = Proxy(upstream.port)
    project = os.path.join(work, "faults.toml")
    with open(project, "w") as f:
        f.write(PROJECT.format(devices=DEVICE.format(name="direct", port=direct.port)
                               + DEVICE.format(name="proxied", port=proxy.port)))
    plan = schedule(seconds)
    total = plan[-1][1] + FAULT_SECONDS + GAP_SECONDS
    samples_path = os.path.join(work, "samples.csv")
    run = subprocess.Popen([fovea, "run", "--headless", project, "--for", f"{total + 2:.0f}s",
                            "--samples", samples_path],
                           stdout=open(os.path.join(work, "fovea.out"), "w"), stderr=subprocess.STDOUT)
    faults = []
    try:
        time.sleep(1.0)  # Fovea connects and polls Good before the schedule begins
        begin = time.time()
        for kind, offset in plan:
            time.sleep(max(0.0, begin + offset - time.time()))
            start = time.time()
            end_fault = inject(kind, direct, proxy)
            time.sleep(max(0.0, start + FAULT_SECONDS - time.time()))
            end_fault()
            faults.append((kind, start, time.time()))
        status = run.wait(timeout=total + 60)
    finally:
        if run.poll() is None:
            run.kill()
        for server in (direct, upstream):
            server.process.send_signal(signal.SIGCONT)
            server.kill()
    if status != 0:
        log(f"soak: fovea run exited {status}: see {work}/fovea.out")
    with open(os.path.join(work, "faults.tsv"), "w") as f:  # the schedule as it ran
        f.write("kind\tstart\tend\n")
        f.writelines(f"{kind}\t{start:.6f}\t{end:.6f}\n" for kind, start, end in faults)
    rows = judge(faults, read_samples(samples_path), log)
    rows.append(("modbus_fovea_exit", status, 0, "status", status == 0))
    for figure, value, goal, unit, passed in rows:
        mark = "-" if passed is None else ("yes" if passed else "no")
        print(f"{figure}\t{value}\t{goal}\t{unit}\t{mark}")


if __name__ == "__main__":
    main()
