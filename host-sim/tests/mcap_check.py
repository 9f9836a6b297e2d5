"""Reads a host-sim MCAP log with the `mcap` package (and `mcap-ros2-support` for CDR
messages) and checks it against the CSV of the same run: one message per tick on every
per-tick channel, one per tick with a reading on /sensors, every value equal to the CSV's.

    python3 mcap_check.py <run.mcap> <run.csv> [<run.candump.log>]

Prints one line per channel (topic, encoding, schema, count) and exits 1 on the first
difference. Independent of the Rust code: the container, the schemas and the CDR or JSON
messages are all read by the Python libraries.
"""

import csv
import json
import struct
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

PER_TICK = {
    "/plant/state": {
        "tick": "tick", "time_s": "time_s", "north_m": "north_m", "east_m": "east_m",
        "depth_m": "depth_m", "roll_rad": "roll_rad", "pitch_rad": "pitch_rad",
        "heading_rad": "heading_rad", "u_m_s": "u_m_s", "v_m_s": "v_m_s", "w_m_s": "w_m_s",
        "p_rad_s": "p_rad_s", "q_rad_s": "q_rad_s", "r_rad_s": "r_rad_s",
        "u_water_m_s": "u_water_m_s", "v_water_m_s": "v_water_m_s",
        "w_water_m_s": "w_water_m_s", "speed_m_s": "speed_m_s",
    },
    "/commands": {
        "tick": "tick_echo", "rpm_cmd": "rpm_cmd", "aileron_cmd_rad": "aileron_cmd_rad",
        "stern_cmd_rad": "stern_cmd_rad", "rudder_cmd_rad": "rudder_cmd_rad",
        **{f"fin{i}_cmd_rad": f"fin{i}_cmd_rad" for i in range(5)},
    },
    "/fins": {"rpm": "rpm", **{f"fin{i}_rad": f"fin{i}_rad" for i in range(5)}},
    "/mode": {"name": "mode"},
    "/faults": {"bits": "faults"},
}
SENSORS = {
    "roll_rad": "sensor_roll_rad", "pitch_rad": "sensor_pitch_rad",
    "heading_rad": "sensor_heading_rad", "yaw_rate_rad_s": "sensor_yaw_rate_rad_s",
    "depth_m": "sensor_depth_m", "speed_m_s": "sensor_speed_m_s", "rpm": "sensor_rpm",
}
SETPOINT = {"heading_rad": "sp_heading_rad", "depth_m": "sp_depth_m", "speed_m_s": "sp_speed_m_s"}
FLOAT32 = {"/sensors", "/commands", "/setpoint"}
MODES = ["idle", "manual", "autopilot", "failsafe", "surface"]


def fail(text):
    print(f"MISMATCH: {text}")
    sys.exit(1)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def same(topic, field, got, want, tick):
    """CSV text against a decoded value: floats as floats (the CSV's text round-trips; the
    float32 fields compared as float32), integers as integers, strings as text."""
    if isinstance(got, float):
        ok = f32(got) == f32(float(want)) if topic in FLOAT32 else got == float(want)
    elif isinstance(got, str):
        ok = got == want
    else:
        ok = got == int(want)
    if not ok:
        fail(f"{topic}.{field} at tick {tick}: {got!r} in the MCAP, {want!r} in the CSV")


def decoded_messages(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        encodings = set()
        for channel_id, channel in sorted(summary.channels.items()):
            schema = summary.schemas[channel.schema_id]
            count = summary.statistics.channel_message_counts.get(channel_id, 0)
            encodings.add(channel.message_encoding)
            print(f"{channel.topic} {channel.message_encoding} {schema.name} "
                  f"({schema.encoding}) {count}")
        if encodings == {"json"}:
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                yield channel.topic, message, json.loads(message.data)
        elif encodings == {"cdr"}:
            for schema, channel, message, decoded in reader.iter_decoded_messages(
                    log_time_order=False):
                # The ros2msg schema's field names, one "<type> <name>" line each.
                names = [line.split()[1] for line in schema.data.decode().splitlines() if line]
                yield channel.topic, message, {n: getattr(decoded, n) for n in names}
        else:
            fail(f"message encodings {encodings}")


def main():
    mcap_path, csv_path = sys.argv[1], sys.argv[2]
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    period_ns = round((float(rows[1]["time_s"]) - float(rows[0]["time_s"])) * 1e9)
    seen = {}
    frames = []
    for topic, message, value in decoded_messages(mcap_path):
        n = seen.get(topic, 0)
        seen[topic] = n + 1
        tick = round(message.log_time / period_ns)
        if message.publish_time != message.log_time:
            fail(f"{topic}: publish time {message.publish_time} != log time {message.log_time}")
        if topic == "/can":
            frames.append((message.log_time, value["id"], bytes(value["data"])))
            continue
        row = rows[tick]
        if round(float(row["time_s"]) * 1e9) != message.log_time:
            fail(f"{topic}: log time {message.log_time} ns, the CSV's tick {tick} is at {row['time_s']} s")
        fields = PER_TICK.get(topic) or {"/sensors": SENSORS, "/setpoint": SETPOINT}[topic]
        for field, column in fields.items():
            same(topic, field, value[field], row[column], tick)
        if topic == "/mode" and MODES[value["mode"]] != row["mode"]:
            fail(f"/mode {value['mode']} at tick {tick}: {row['mode']} in the CSV")
    for topic in PER_TICK:
        if seen.get(topic) != len(rows):
            fail(f"{topic}: {seen.get(topic)} messages for {len(rows)} ticks")
    with_reading = sum(1 for r in rows if r["sensor_valid"] == "1")
    if seen.get("/sensors", 0) != with_reading:
        fail(f"/sensors: {seen.get('/sensors')} messages, {with_reading} ticks with a reading")
    with_setpoint = sum(1 for r in rows if r["sp_heading_rad"] != "")
    if seen.get("/setpoint", 0) != with_setpoint:
        fail(f"/setpoint: {seen.get('/setpoint')} messages, {with_setpoint} ticks with one")
    if len(sys.argv) > 3:
        import can
        captured = [(round(m.timestamp * 1e6) * 1000, m.arbitration_id, bytes(m.data))
                    for m in can.CanutilsLogReader(sys.argv[3])]
        if captured != frames:
            fail(f"/can: {len(frames)} frames, the capture has {len(captured)} (or they differ)")
    print(f"ok: {len(rows)} ticks, " + ", ".join(f"{t} {n}" for t, n in sorted(seen.items())))


main()
