#!/usr/bin/python3
"""An independent Sparkplug B host for the tests: Debian's python3-paho-mqtt (1.x API)
subscribes to a group, python3-protobuf decodes every payload with a module that protoc
generated from adapters/sparkplug/sparkplug_b.proto, and a JSON summary is written when
the node's NDEATH has come (or after --seconds).

usage: sparkplug_listener.py PORT GROUP NODE PROTO_MODULE_DIR OUT.json READY_FILE
"""
import json
import sys
import threading

import paho.mqtt.client as mqtt

port, group, node, module_dir, out_path, ready_path = sys.argv[1:7]
sys.path.insert(0, module_dir)
import sparkplug_b_pb2  # noqa: E402  (generated at test time)

summary = {"births": 0, "deaths": 0, "data": 0, "samples": 0, "seq_ok": True,
           "birth_metrics": [], "birth_bdseq": None, "death_bdseq": None,
           "properties": {}, "first_values": {}}
aliases = {}
done = threading.Event()
expected_seq = [None]


def on_connect(client, userdata, flags, rc):
    client.subscribe("spBv1.0/%s/+/%s" % (group, node), qos=0)


def on_subscribe(client, userdata, mid, granted):
    open(ready_path, "w").close()


def on_message(client, userdata, msg):
    kind = msg.topic.split("/")[2]
    p = sparkplug_b_pb2.Payload()
    p.ParseFromString(msg.payload)
    if kind == "NBIRTH":
        summary["births"] += 1
        expected_seq[0] = (p.seq + 1) % 256
        for m in p.metrics:
            if m.name == "bdSeq":
                summary["birth_bdseq"] = m.long_value
                continue
            summary["birth_metrics"].append(m.name)
            aliases[m.alias] = m.name
            props = dict(zip(m.properties.keys, m.properties.values))
            if m.name == "coolant_temp":
                summary["properties"] = {
                    "datatype": m.datatype,
                    "engUnit": props["engUnit"].string_value,
                    "engLow": props["engLow"].double_value,
                    "engHigh": props["engHigh"].double_value,
                    "expectedPeriodNs": props["expectedPeriodNs"].long_value,
                }
    elif kind == "NDATA":
        summary["data"] += 1
        if p.seq != expected_seq[0]:
            summary["seq_ok"] = False
        expected_seq[0] = (p.seq + 1) % 256
        for m in p.metrics:
            summary["samples"] += 1
            name = aliases.get(m.alias, "?")
            if name not in summary["first_values"]:
                nanos = 0
                for k, v in zip(m.properties.keys, m.properties.values):
                    if k == "timestampNanos":
                        nanos = v.int_value
                summary["first_values"][name] = [m.timestamp * 1000000 + nanos, m.double_value]
    elif kind == "NDEATH":
        summary["deaths"] += 1
        for m in p.metrics:
            if m.name == "bdSeq":
                summary["death_bdseq"] = m.long_value
        done.set()


client = mqtt.Client()
client.on_connect = on_connect
client.on_subscribe = on_subscribe
client.on_message = on_message
client.connect("127.0.0.1", int(port), 30)
client.loop_start()
done.wait(120)
client.loop_stop()
with open(out_path, "w") as f:
    json.dump(summary, f)
