"""An independent operator console (python-can) for the autopilot bus.

usage:
  operator.py <iface> param <key> <value>   ParamSet (counter 0), wait for the ParamAck, print it
  operator.py <iface> get <key>             ParamGet (counter 0), wait for the ParamAck, print it
  operator.py <iface> mode <name>           ModeRequest (counter 0): idle manual autopilot surface reset
  operator.py <iface> bus-off               an error frame reporting bus-off (CAN_ERR_BUSOFF)
  operator.py <iface> garbage <n>           n frames on protocol IDs with broken E2E trailers
"""

import json
import random
import struct
import sys
import time

import can

import e2e

PARAM_SET, PARAM_ACK, PARAM_GET, MODE_REQUEST = 0x050, 0x051, 0x052, 0x030
MODES = ["idle", "manual", "autopilot", "surface", "reset"]


def param(bus, key, value):
    body = struct.pack("<Hf", key, value)  # ParamSet: key u16, value f32
    bus.send(can.Message(arbitration_id=PARAM_SET, is_extended_id=False, is_fd=True,
                         data=e2e.protect(PARAM_SET, 0, body)))
    return print_ack(bus)


def get(bus, key):
    bus.send(can.Message(arbitration_id=PARAM_GET, is_extended_id=False, is_fd=True,
                         data=e2e.protect(PARAM_GET, 0, struct.pack("<H", key))))
    return print_ack(bus)


def print_ack(bus):
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline:
        msg = bus.recv(timeout=0.2)
        if msg is None or msg.arbitration_id != PARAM_ACK:
            continue
        data = bytes(msg.data)
        # ParamAck: key u16 at byte 3, status u8 at 5, value f32 at 6.
        got_key, status, got_value = struct.unpack_from("<HBf", data, 3)
        print(json.dumps({"crc_ok": e2e.check(PARAM_ACK, data), "key": got_key,
                          "status": status, "value": str(got_value), "len": len(data)}))
        return 0
    print(json.dumps({"error": "no ParamAck within 5 s"}))
    return 1


def mode(bus, name):
    body = bytes([MODES.index(name)])  # ModeRequest: the variant index, one byte
    bus.send(can.Message(arbitration_id=MODE_REQUEST, is_extended_id=False, is_fd=True,
                         data=e2e.protect(MODE_REQUEST, 0, body)))
    return 0


def bus_off(bus):
    # CAN_ERR_FLAG is set by python-can for error frames; class CAN_ERR_BUSOFF = 0x40.
    bus.send(can.Message(arbitration_id=0x40, is_error_frame=True, is_extended_id=False,
                         dlc=8, data=bytes(8)))
    return 0


def garbage(bus, count):
    rng = random.Random(1234)
    ids = [0x010, 0x020, 0x030, 0x031, 0x032, 0x040, 0x050, 0x702]
    for _ in range(count):
        can_id = rng.choice(ids)
        size = rng.choice(e2e.FD_SIZES[3:])
        data = bytearray(rng.getrandbits(8) for _ in range(size))
        if e2e.check(can_id, data):
            data[0] ^= 0xFF
        bus.send(can.Message(arbitration_id=can_id, is_extended_id=False, is_fd=True,
                             data=bytes(data)))
        time.sleep(0.001)
    return 0


def main():
    iface, command = sys.argv[1], sys.argv[2]
    with can.Bus(interface="socketcan", channel=iface, fd=True) as bus:
        if command == "param":
            return param(bus, int(sys.argv[3]), float(sys.argv[4]))
        if command == "get":
            return get(bus, int(sys.argv[3]))
        if command == "mode":
            return mode(bus, sys.argv[3])
        if command == "bus-off":
            return bus_off(bus)
        if command == "garbage":
            return garbage(bus, int(sys.argv[3]))
    print("unknown command " + command)
    return 2


if __name__ == "__main__":
    sys.exit(main())
