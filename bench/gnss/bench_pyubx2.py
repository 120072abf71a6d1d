#!/usr/bin/env python3
"""Times pyubx2 parsing FILE (UBX + NMEA, full decode) in-process; prints JSON
{"bytes": n, "messages": m, "seconds": s}. Used by bench_gnss_parse for the side-by-side."""
import json
import sys
import time

from pyubx2 import UBXReader, NMEA_PROTOCOL, UBX_PROTOCOL


def main():
    path = sys.argv[1]
    with open(path, "rb") as f:
        data = f.read()
    import io
    t0 = time.perf_counter()
    rdr = UBXReader(io.BytesIO(data), protfilter=NMEA_PROTOCOL | UBX_PROTOCOL, quitonerror=0)
    n = 0
    for _raw, msg in rdr:
        if msg is not None:
            n += 1
    dt = time.perf_counter() - t0
    print(json.dumps({"bytes": len(data), "messages": n, "seconds": dt}))


if __name__ == "__main__":
    main()
