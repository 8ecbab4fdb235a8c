#!/usr/bin/python3
"""The end-to-end bench's peer: the same samples as the Fovea edge publishes, as JSON
through the same mosquitto, with Debian's python3-paho-mqtt (1.x API) at both ends.

  json_peer.py sub PORT TOPIC COUNT OUT.json READY_FILE
      subscribes (QoS 0), takes each message apart (a JSON array of [signal, t_ns, value]),
      and when COUNT samples have come writes {"samples", "first_t_ns", "last_arrival_ns",
      "latencies_ns"}: each sample's arrival (time.time_ns(), the same host's wall clock
      the publisher stamped it with) minus its time, one figure per sample.
  json_peer.py pub PORT TOPIC COUNT SIGNALS RATE BATCH
      makes COUNT samples, SIGNALS at each time, stamped with the wall clock when made,
      and publishes them BATCH to a message (QoS 0), as the edge batches its NDATA.
      RATE samples/s offered (one time every SIGNALS/RATE s), or 0: as fast as it can.
"""
import json
import sys
import threading
import time

import paho.mqtt.client as mqtt


def subscribe(port, topic, count, out_path, ready_path):
    done = threading.Event()
    state = {"samples": 0, "first_t_ns": None, "last_arrival_ns": 0, "latencies_ns": []}

    def on_connect(client, userdata, flags, rc):
        client.subscribe(topic, qos=0)

    def on_subscribe(client, userdata, mid, granted):
        open(ready_path, "w").close()

    def on_message(client, userdata, msg):
        rows = json.loads(msg.payload)
        now = time.time_ns()
        if state["first_t_ns"] is None:
            state["first_t_ns"] = rows[0][1]
        state["latencies_ns"].extend(now - t for _, t, _ in rows)
        state["samples"] += len(rows)
        state["last_arrival_ns"] = now
        if state["samples"] >= count:
            done.set()

    client = mqtt.Client(client_id="fovea-json-sub")
    client.on_connect = on_connect
    client.on_subscribe = on_subscribe
    client.on_message = on_message
    client.connect("127.0.0.1", port, keepalive=60)
    client.loop_start()
    done.wait(timeout=300)
    client.loop_stop()
    with open(out_path, "w") as f:
        json.dump(state, f)


def publish(port, topic, count, signals, rate, batch):
    connected = threading.Event()
    client = mqtt.Client(client_id="fovea-json-pub")
    client.on_connect = lambda c, u, f, rc: connected.set()
    client.max_queued_messages_set(0)  # unbounded, as the edge waits for the network
    client.connect("127.0.0.1", port, keepalive=60)
    client.loop_start()
    connected.wait(timeout=10)
    period_ns = int(signals * 1e9 / rate) if rate > 0 else 0
    rows = []
    info = None
    start = time.time_ns()
    made = 0
    tick = 0
    while made < count:
        if period_ns:
            due = start + tick * period_ns
            while time.time_ns() < due:
                time.sleep(max(0.0, (due - time.time_ns()) / 1e9 - 0.0002))
        t = time.time_ns()
        for s in range(min(signals, count - made)):
            rows.append(["s%d" % s, t, float((made + s) % 1000)])
        made += min(signals, count - made)
        tick += 1
        if len(rows) >= batch or made >= count:
            info = client.publish(topic, json.dumps(rows, separators=(",", ":")), qos=0)
            rows = []
    if info is not None:
        info.wait_for_publish(timeout=60)
    client.loop_stop()
    client.disconnect()


role = sys.argv[1]
if role == "sub":
    subscribe(int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), sys.argv[5], sys.argv[6])
else:
    publish(int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), int(sys.argv[5]),
            float(sys.argv[6]), int(sys.argv[7]))
