"""Decodes a candump capture with cantools, using only the bus's DBC (protocol/auv.dbc).

usage: dbc_decode.py <auv.dbc> <capture.log> <out.jsonl>
Writes one JSON object per frame of the capture, in order: CAN ID, message name, length,
every signal as cantools decodes it (raw numbers: enums as their index; floats as
{"f32": bit pattern}) and every enum
signal's name from the DBC's value table ("choices"). A frame whose ID the DBC does not
know, or that cantools refuses, is an error: the script exits 1 naming it."""

import json
import struct
import sys

import cantools


def parse(line):
    """`(time) iface ID##Fhex` (FD) or `(time) iface ID#hex` (classic): (id, bytes)."""
    fields = line.split()
    if len(fields) != 3:
        return None
    can_id, sep, data = fields[2].partition("#")
    if not sep:
        return None
    if data.startswith("#"):
        data = data[2:]  # "##" then one hex digit of FD flags
    return int(can_id, 16), bytes.fromhex(data)


def main():
    dbc, capture, out = sys.argv[1], sys.argv[2], sys.argv[3]
    db = cantools.database.load_file(dbc)
    decoded = []
    with open(capture) as f:
        for number, line in enumerate(f, 1):
            frame = parse(line.strip())
            if frame is None:
                continue
            can_id, data = frame
            try:
                message = db.get_message_by_frame_id(can_id)
                signals = message.decode(data, decode_choices=False, scaling=False)
                named = message.decode(data, decode_choices=True)
            except (KeyError, cantools.database.DecodeError) as error:
                print("line %d: %s: %r" % (number, line.strip(), error))
                return 1
            # Floats as their f32 bit pattern: exact, and JSON has no NaN.
            signals = {name: {"f32": struct.unpack("<I", struct.pack("<f", value))[0]}
                       if message.get_signal_by_name(name).is_float else value
                       for name, value in signals.items()}
            choices = {name: str(value) for name, value in named.items()
                       if isinstance(value, cantools.database.namedsignalvalue.NamedSignalValue)}
            decoded.append({"id": can_id, "name": message.name, "len": len(data),
                            "fd": message.is_fd, "signals": signals, "choices": choices})
    with open(out, "w") as f:
        for entry in decoded:
            f.write(json.dumps(entry, sort_keys=True) + "\n")
    print("decoded %d frames" % len(decoded))
    return 0


if __name__ == "__main__":
    sys.exit(main())
