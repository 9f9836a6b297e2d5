"""The autopilot bus protocol's E2E check, written from its README, independently of the
Rust crate: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over bytes 2.. of the frame, the
data ID (0xA000 | CAN ID, little-endian) and the frame length (u16, little-endian), stored
little-endian in bytes 0-1; byte 2 is the 8-bit sequence counter. Since protocol 3.0 every
field has a fixed offset (protocol/README.md): the peers read them with struct."""

import struct

KNOWN = {0x010: "ActuatorFrame", 0x020: "SensorFrame", 0x030: "ModeRequest",
         0x031: "ManualCommand", 0x032: "Setpoint", 0x040: "Status", 0x050: "ParamSet",
         0x051: "ParamAck", 0x052: "ParamGet"}
FD_SIZES = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]


def name(can_id):
    if 0x700 <= can_id <= 0x77F:
        return "Heartbeat%d" % (can_id - 0x700)
    return KNOWN.get(can_id)


def _table():
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
        table.append(crc)
    return table


_TABLE = _table()


def crc16(data, crc=0xFFFF):
    for byte in data:
        crc = ((crc << 8) & 0xFFFF) ^ _TABLE[(crc >> 8) ^ byte]
    return crc


def check(can_id, data):
    """True when the CRC of `data` (a whole frame) matches."""
    if len(data) < 3:
        return False
    tail = struct.pack("<HH", 0xA000 | can_id, len(data))
    return crc16(bytes(data[2:]) + tail) == data[0] | (data[1] << 8)


def protect(can_id, counter, body):
    """A frame: CRC, counter, body, zero padding to the next CAN FD size."""
    length = next(size for size in FD_SIZES if size >= 3 + len(body))
    frame = bytearray([0, 0, counter]) + bytearray(body)
    frame += bytes(length - len(frame))
    crc = crc16(bytes(frame[2:]) + struct.pack("<HH", 0xA000 | can_id, length))
    frame[0], frame[1] = crc & 0xFF, crc >> 8
    return bytes(frame)
