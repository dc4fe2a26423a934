"""Independent reader of a finepoint MCAP file (tests/mcap_round_trip.rs).

Reads FILE.mcap with the `mcap` PyPI package (not finepoint's code) and
compares it with the CSV files finepoint wrote of the same run: every field
of every wire message against `log --csv`'s sensors/estimate/command/applied
.csv, the truth channel against the run's trajectory.csv, the latency split
against the CSV stamps. Prints one JSON object of facts and mismatches on
stdout; the Rust test asserts on it.

usage: check_mcap.py FILE.mcap CSV_DIR TRAJECTORY_CSV
"""

import csv
import json
import sys

from mcap.reader import make_reader

WIRE = {"/sensors": "sensors.csv", "/estimate": "estimate.csv", "/command": "command.csv", "/applied": "applied.csv"}


def cell(text):
    """A CSV cell as a number: an integer when it is written as one."""
    return int(text) if text.lstrip("-").isdigit() else float(text)


def rows(path):
    with open(path, newline="") as f:
        return [{k: cell(v) for k, v in r.items()} for r in csv.DictReader(f)]


def flat(msg):
    """A wire message with its arrays spread into the CSV's name_i columns."""
    out = {}
    for k, v in msg.items():
        if isinstance(v, list):
            out.update({f"{k}_{i}": x for i, x in enumerate(v)})
        else:
            out[k] = v
    return out


def main(path, csv_dir, trajectory):
    facts = {"channels": {}, "mismatches": [], "compared": {}, "metadata": {}, "in_file_order": True}
    per_topic = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        facts["chunk_compressions"] = sorted({c.compression for c in summary.chunk_indexes})
        facts["chunks"] = len(summary.chunk_indexes)
        facts["schemas"] = sorted(s.name for s in summary.schemas.values())
        facts["schema_encodings"] = sorted({s.encoding for s in summary.schemas.values()})
        for m in reader.iter_metadata():
            facts["metadata"][m.name] = dict(m.metadata)
        last = -1
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if message.log_time < last:
                facts["in_file_order"] = False
            last = message.log_time
            body = json.loads(message.data)
            props = json.loads(schema.data)
            per_topic.setdefault(channel.topic, []).append((message, body))
            c = facts["channels"].setdefault(
                channel.topic,
                {"schema": schema.name, "message_encoding": channel.message_encoding, "count": 0,
                 "log_times_increasing": True, "keys_in_schema": True, "required_present": True},
            )
            c["count"] += 1
            if not set(body) <= set(props["properties"]):
                c["keys_in_schema"] = False
            if not set(props.get("required", [])) <= set(body):
                c["required_present"] = False
    for topic, msgs in per_topic.items():
        times = [m.log_time for m, _ in msgs]
        facts["channels"][topic]["log_times_increasing"] = all(a < b for a, b in zip(times, times[1:]))

    def mismatch(topic, tick, field, mcap_value, csv_value):
        if len(facts["mismatches"]) < 20:
            facts["mismatches"].append({"topic": topic, "tick": tick, "field": field, "mcap": mcap_value, "csv": csv_value})

    def compare(topic, tick, field, mcap_value, csv_value):
        facts["compared"][topic] = facts["compared"].get(topic, 0) + 1
        if mcap_value != csv_value:
            mismatch(topic, tick, field, mcap_value, csv_value)

    sensors = rows(f"{csv_dir}/sensors.csv")
    estimates = rows(f"{csv_dir}/estimate.csv")
    for topic, name in WIRE.items():
        table = rows(f"{csv_dir}/{name}")
        msgs = per_topic.get(topic, [])
        if len(msgs) != len(table):
            mismatch(topic, None, "count", len(msgs), len(table))
        for (message, body), row, s in zip(msgs, table, sensors):
            body = flat(body)
            if set(body) != set(row):
                mismatch(topic, row["tick"], "columns", sorted(body), sorted(row))
            for k, v in row.items():
                compare(topic, row["tick"], k, body.get(k), v)
            # log time = simulated time; the sensors' publish time = their stamp
            compare(topic, row["tick"], "log_time", message.log_time, s["t_ns"])
            if topic == "/sensors":
                compare(topic, row["tick"], "publish_time", message.publish_time, s["publish_mono_ns"])
    traj = rows(trajectory)
    for (message, body), row in zip(per_topic.get("/truth/pointing", []), traj):
        for k in ["los_err_arcsec", "los_yaw_arcsec", "los_pitch_arcsec", "att_err_true_x_arcsec"]:
            compare("/truth/pointing", row["tick"], k, body[k], row[k])
    for (message, body), p in zip(per_topic.get("/truth/attitude", []), per_topic.get("/truth/pointing", [])):
        q, w = body["pose"]["orientation"], p[1]["q_bn"]
        compare("/truth/attitude", p[1]["tick"], "orientation", [q["w"], q["x"], q["y"], q["z"]], w)
        t = body["timestamp"]
        compare("/truth/attitude", p[1]["tick"], "timestamp", t["sec"] * 10**9 + t["nsec"], message.log_time)
    for (message, body), s, e in zip(per_topic.get("/latency", []), sensors, estimates):
        hop = e["received_mono_ns"] - s["publish_mono_ns"]
        compare("/latency", s["tick"], "sensors_to_estimator_ns", body["sensors_to_estimator_ns"], hop)
        compare("/latency", s["tick"], "estimator_compute_ns", body["estimator_compute_ns"], e["compute_ns"])
    facts["end_to_end_known"] = sum(1 for _, b in per_topic.get("/latency", []) if b["end_to_end_ns"] is not None)
    print(json.dumps(facts))


if __name__ == "__main__":
    main(*sys.argv[1:4])
