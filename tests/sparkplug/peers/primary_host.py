#!/usr/bin/python3
"""A primary host application for the store-and-forward tests, independent of Fovea:
Debian's python3-paho-mqtt (1.x API) with python3-protobuf. On every (re)connect it
subscribes to one node at QoS 1 and then publishes its STATE online (retained, Sparkplug
3.0.0 5.2; offline as its will), so the edge sends only while it listens. It keeps every
sample of every NDATA once (by signal and time, in the order they came), counts the
historical ones and the repeats, and writes a JSON summary when the node's NDEATH has come.

usage: primary_host.py PORT GROUP NODE HOST_ID PROTO_MODULE_DIR OUT.json
"""
import json
import sys
import threading
import time

import paho.mqtt.client as mqtt

port, group, node, host_id, module_dir, out_path = sys.argv[1:7]
sys.path.insert(0, module_dir)
import sparkplug_b_pb2  # noqa: E402  (generated at test time)

state_topic = "spBv1.0/STATE/" + host_id
summary = {"births": 0, "data": 0, "historical": 0, "repeats": 0, "connects": 0,
           "samples": [], "status": []}
aliases = {}
seen = set()
done = threading.Event()


def state(online):
    return json.dumps({"online": online, "timestamp": int(time.time() * 1000)})


def on_connect(client, userdata, flags, rc):
    summary["connects"] += 1
    client.subscribe([("spBv1.0/%s/+/%s" % (group, node), 1),
                      ("fovea/status/%s/%s" % (group, node), 1)])


def on_subscribe(client, userdata, mid, granted):
    client.publish(state_topic, state(True), qos=1, retain=True)


def nanos_of(m):
    for k, v in zip(m.properties.keys, m.properties.values):
        if k == "timestampNanos":
            return v.int_value
    return 0


def on_message(client, userdata, msg):
    if msg.topic.startswith("fovea/status/"):
        summary["status"].append(msg.payload.decode())
        return
    kind = msg.topic.split("/")[2]
    p = sparkplug_b_pb2.Payload()
    p.ParseFromString(msg.payload)
    if kind == "NBIRTH":
        summary["births"] += 1
        for m in p.metrics:
            if m.HasField("alias"):
                aliases[m.alias] = m.name
    elif kind == "NDATA":
        summary["data"] += 1
        for m in p.metrics:
            t = m.timestamp * 1000000 + nanos_of(m)
            key = (m.alias, t)
            if m.is_historical:
                summary["historical"] += 1
            if key in seen:
                summary["repeats"] += 1
                continue
            seen.add(key)
            summary["samples"].append([aliases.get(m.alias, "?"), t, m.double_value])
    elif kind == "NDEATH":
        done.set()


client = mqtt.Client()
client.will_set(state_topic, state(False), qos=1, retain=True)
client.reconnect_delay_set(min_delay=1, max_delay=1)
client.on_connect = on_connect
client.on_subscribe = on_subscribe
client.on_message = on_message
client.connect("127.0.0.1", int(port), 30)
client.loop_start()
done.wait(180)
client.publish(state_topic, state(False), qos=1, retain=True).wait_for_publish()
client.loop_stop()
with open(out_path, "w") as f:
    json.dump(summary, f)
