#!/usr/bin/env python3
"""Reference decoder for test_dbc_cantools: decode every frame of a candump log with PyPI cantools.

    cantools_decode.py DBC LOG  ->  one JSON object per frame on stdout:
        {"name": message or null, "raw": {signal: int}, "phys": {signal: number}}
    or  {"error": "..."} when cantools refuses the frame.
"""
import json
import sys

import cantools


def main():
    db = cantools.database.load_file(sys.argv[1], strict=True)
    out = sys.stdout
    with open(sys.argv[2], encoding='ascii') as f:
        for line in f:
            parts = line.split()
            ident, _, data = parts[2].partition('#')
            frame_id = int(ident, 16)
            payload = bytes.fromhex(data)
            try:
                msg = db.get_message_by_frame_id(frame_id)
            except KeyError:
                out.write('{"name": null}\n')
                continue
            try:
                raw = msg.decode(payload, decode_choices=False, scaling=False)
                phys = msg.decode(payload, decode_choices=False, scaling=True)
            except Exception as e:  # noqa: BLE001 - reported to the C++ side
                out.write(json.dumps({"error": str(e)}) + "\n")
                continue
            out.write(json.dumps({"name": msg.name, "raw": raw, "phys": phys}) + "\n")


if __name__ == '__main__':
    main()
