#!/usr/bin/env python3
"""Reference decoder for the GNSS tests: prints one JSON object per message of a UBX/NMEA
stream as PyPI pyubx2 (UBX) and pynmeagps (NMEA, via pyubx2's NMEA pass-through) decode it.

Usage: pyref_decode.py FILE [--types NAV-PVT,GNGGA,...]
Output per line: {"type": identity, <attribute>: value, ...}; datetime.time/date as isoformat,
bytes as hex. Only the named types are printed (all when --types is absent)."""
import datetime
import json
import sys

from pyubx2 import UBXReader, NMEA_PROTOCOL, UBX_PROTOCOL


def conv(v):
    if isinstance(v, (datetime.time, datetime.date, datetime.datetime)):
        return v.isoformat()
    if isinstance(v, bytes):
        return v.hex()
    return v


def main():
    path = sys.argv[1]
    types = None
    if len(sys.argv) > 3 and sys.argv[2] == "--types":
        types = set(sys.argv[3].split(","))
    out = sys.stdout
    with open(path, "rb") as f:
        rdr = UBXReader(f, protfilter=NMEA_PROTOCOL | UBX_PROTOCOL, quitonerror=0, validate=1)
        for _raw, msg in rdr:
            if msg is None:
                continue
            ident = msg.identity
            if types is not None and ident not in types:
                continue
            d = {"type": ident}
            for k, v in vars(msg).items():
                if k.startswith("_"):
                    continue
                d[k] = conv(v)
            out.write(json.dumps(d) + "\n")


if __name__ == "__main__":
    main()
