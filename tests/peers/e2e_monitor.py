"""An independent bus peer (python-can): checks every protocol frame on the bus with its own
E2E implementation (e2e.py) while a run goes on.

usage: e2e_monitor.py <iface> <out.json>
Writes <out.json>.ready once listening; stops when <out.json>.stop exists and every queued
frame was taken; then writes, per
stream, frames seen, CRC failures, counter steps (in sequence, repeated, jumps) and, for
actuator frames, whether the echoed tick ever went backwards."""

import json
import os
import socket
import struct
import sys

import can

import e2e

SO_RCVBUFFORCE = 33  # Linux: like SO_RCVBUF, above rmem_max (needs CAP_NET_ADMIN)


def listen(iface, out):
    """Receives every frame until the stop file appears; the raw frames, in order."""
    frames = []
    with can.Bus(interface="socketcan", channel=iface, fd=True) as bus:
        # A deep receive queue: the checks run after the run, so a slow interpreter (the
        # TCG VM) only has to keep up with recv(), and the kernel must not drop frames.
        sock = bus.socket
        try:
            sock.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, 8 << 20)
        except OSError:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
        open(out + ".ready", "w").close()
        while True:
            msg = bus.recv(timeout=0.2)
            if msg is None:
                # Stop only once the queue is drained: the stop file comes after the run.
                if os.path.exists(out + ".stop"):
                    break
                continue
            if msg.is_error_frame or msg.is_extended_id:
                continue
            frames.append((msg.arbitration_id, bytes(msg.data)))
    return frames


def check(frames):
    streams = {}
    for can_id, data in frames:
        name = e2e.name(can_id)
        if name is None:
            continue
        s = streams.setdefault(name, {"frames": 0, "crc_ok": 0, "crc_bad": 0,
                                      "in_sequence": 0, "repeated": 0, "jumps": 0,
                                      "last": None, "tick_backwards": 0, "last_tick": None})
        s["frames"] += 1
        if not e2e.check(can_id, data):
            s["crc_bad"] += 1
            continue
        s["crc_ok"] += 1
        counter = data[2]
        if s["last"] is not None:
            delta = (counter - s["last"]) % 256
            key = "in_sequence" if delta == 1 else "repeated" if delta == 0 else "jumps"
            s[key] += 1
        s["last"] = counter
        if name == "ActuatorFrame":
            (tick,) = struct.unpack_from("<I", data, 3)  # ActuatorFrame.tick, u32 at byte 3
            if s["last_tick"] is not None and tick < s["last_tick"]:
                s["tick_backwards"] += 1
            s["last_tick"] = tick
    return streams


def main():
    iface, out = sys.argv[1], sys.argv[2]
    streams = check(listen(iface, out))
    with open(out, "w") as f:
        json.dump(streams, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
