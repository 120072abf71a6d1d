#!/usr/bin/env python3
"""Stand-in for `netrec-hil run SCENARIO --out DIR --seed N` in the campaign tests.

Reads the scenario TOML written by netrec-campaign and writes DIR/summary.json (the netrec-hil
contract of issue 6) with outcomes that are simple, known functions of the parameters, so the
tests know which scenarios must pass. With NETREC_LCM_PYTHON set it also writes an LCM log of a
synthetic catch (sim_truth_t, wire_tension_t, supervisor_state_t, supervisor_event_t) for
scripts/plot-run. Every call is appended to $FAKE_HIL_CALLS (resume tests).

Outcome rules: wind = wind.speed_mps (0), off = aircraft.start_ned_m[1] (0);
caught = |off| < 1.5 and wind < 7; impact_relative_speed = 8 + 0.2 wind;
peak tension = 60 + 10 wind + 20 |off|; faults.tension_silent_after_s >= 0 -> ABORT
"tension stale" and not caught. fake.exit_code, fake.sleep_s, fake.no_summary: test hooks. Without --no-snapshots it writes
snapshots/00_fake_side.png; a call whose --out ends in snapshot-run is logged with that tag.
"""
import json
import math
import os
import struct
import sys
import time
import tomllib


def main(argv):
    if len(argv) < 6 or argv[0] != "run" or argv[2] != "--out" or argv[4] != "--seed":
        print("usage: fake run SCENARIO --out DIR --seed N", file=sys.stderr)
        return 2
    scen_path, out, seed = argv[1], argv[3], int(argv[5])
    calls = os.environ.get("FAKE_HIL_CALLS")
    if calls:
        with open(calls, "a") as f:
            # A snapshot rerun (out dir .../snapshot-run) is marked: tests count main runs apart.
            tag = " snapshot-run" if os.path.basename(os.path.normpath(out)) == "snapshot-run" else ""
            f.write(os.path.basename(scen_path) + tag + "\n")
    with open(scen_path, "rb") as f:
        sc = tomllib.load(f)
    fake = sc.get("fake", {})
    if fake.get("sleep_s"):
        time.sleep(float(fake["sleep_s"]))
    wind = float(sc.get("wind", {}).get("speed_mps", 0.0))
    off = float(sc.get("aircraft", {}).get("start_ned_m", [0, 0, 0])[1])
    silent = float(sc.get("faults", {}).get("tension_silent_after_s", -1.0))
    aborted = silent >= 0
    caught = abs(off) < 1.5 and wind < 7 and not aborted
    t_imp = 17.33
    states = [[0.0, "INIT", ""], [0.01, "STANDBY", "inputs valid"], [1.0, "APPROACH", "aircraft on runway"],
              [5.33, "START", "aircraft at r0"]]
    if aborted:
        states.append([silent, "ABORT", "tension stale (wire 1)"])
    else:
        states.append([t_imp, "CATCH", "impact"])
        states.append([t_imp + 3.0, "END", "caught" if caught else "missed"])
    summary = {
        "caught": caught,
        "impact_relative_speed_mps": 8.0 + 0.2 * wind,
        "net_speed_at_impact_mps": 7.0 - 0.05 * wind,
        "miss_distance_m": abs(off),
        "peak_tension_n": [60.0 + 10 * wind + 20 * abs(off), 55.0 + 10 * wind],
        "steady_tension_z_n": [18.0, 18.1],
        "min_vehicle_separation_m": 4.8 - 0.1 * wind,
        "supervisor_states": states,
        "state_at_impact": None if aborted else "START",
        "impact_t_s": t_imp,
        "sim_time_s": 22.0,
        "wall_time_s": 0.05,
        "real_time_factor": 440.0,
        "seed": seed,
        "scenario": sc.get("scenario", {}).get("name", "fake"),
        "snapshots": [] if "--no-snapshots" in argv else ["snapshots/00_fake_side.png"],
        "time_breakdown_s": {"physics": 0.03, "render": 0.01, "io": 0.01},
        "lcm_log": "run.lcmlog",
    }
    os.makedirs(out, exist_ok=True)
    if "--no-snapshots" not in argv:
        os.makedirs(os.path.join(out, "snapshots"), exist_ok=True)
        with open(os.path.join(out, "snapshots", "00_fake_side.png"), "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n")
    if os.environ.get("NETREC_LCM_PYTHON"):
        write_log(os.path.join(out, "run.lcmlog"), t_imp, caught, off, states)
    if not fake.get("no_summary"):
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
    return int(fake.get("exit_code", 0))


def write_log(path, t_imp, caught, off, states):
    sys.path.insert(0, os.environ["NETREC_LCM_PYTHON"])
    import netrec
    events = []
    ev = [0]

    def add(t, chan, msg):
        data = msg.encode()
        c = chan.encode()
        events.append(struct.pack(">IqqII", 0xEDA1DA01, ev[0], int(t * 1e6), len(c), len(data)) + c + data)
        ev[0] += 1

    g = 9.81
    for k in range(0, 440):
        t = k * 0.05
        # Aircraft at 15 m/s from x = -260; net accelerating 0 -> 7 m/s over 12 s from t = 5.33.
        tau = min(max((t - 5.33) / 12.0, 0.0), 1.0)
        net_v = 7.0 * (3 * tau ** 2 - 2 * tau ** 3)
        net_x = -40.0 + 7.0 * 12.0 * (tau ** 3 - 0.5 * tau ** 4)
        ac_x, ac_v = -260.0 + 15.0 * t, 15.0
        after = caught and t >= t_imp
        if after:
            dt = t - t_imp
            v = 7.0 + (net_v - 7.0) + 1.5 * math.exp(-dt) * math.cos(2.5 * dt)
            ac_v = net_v = v
            ac_x = net_x
        tr = netrec.sim_truth_t()
        tr.header.t_us = int(t * 1e6)
        tr.header.seq = k
        tr.header.source_id = "fake"
        for i, (x, y, v) in enumerate(((ac_x, off if not after else 0.0, ac_v), (net_x, 2.5, net_v), (net_x, -2.5, net_v))):
            vs = netrec.vehicle_state_t()
            vs.vehicle_id = i
            vs.position_ned_m = [x, y, -17.4 if i == 0 else -20.0]
            vs.velocity_ned_mps = [v, 0.0, 0.0]
            vs.attitude_q_wxyz = [1.0, 0.0, 0.0, 0.0]
            tr.vehicles[i] = vs
        tz = 0.5 * 0.675 * g + (0.5 * 3.0 * g * (1 - math.exp(-(t - t_imp) * 3)) if after else 0.0)
        for i in range(2):
            w = netrec.wire_tension_t()
            w.vehicle_id = i + 1
            w.force_ned_n = [-2.0 if after else 0.0, (-1) ** i * 4.0, tz]
            w.tension_n = math.sqrt(sum(c * c for c in w.force_ned_n))
            w.valid = True
            tr.wires[i] = w
            m = netrec.wire_tension_t()
            m.header.t_us = int(t * 1e6)
            m.vehicle_id = i + 1
            m.force_ned_n = [c + 0.3 for c in w.force_ned_n]
            m.tension_n = w.tension_n
            m.valid = True
            add(t, "TENSION_%d" % (i + 1), m)
        tr.net_centroid_ned_m = [net_x, 0.0, -17.4]
        tr.net_velocity_ned_mps = [net_v, 0.0, 0.0]
        tr.caught = after
        tr.hooks_engaged = 7 if after else 0
        add(t, "SIM_TRUTH", tr)
        st = netrec.supervisor_state_t()
        st.header.t_us = int(t * 1e6)
        cur = [s for s in states if s[0] <= t]
        st.state_name = cur[-1][1] if cur else "INIT"
        st.reason = cur[-1][2] if cur else ""
        st.aircraft_path_m = [ac_x, off if not after else 0.0, 0.0]
        st.centroid_path_m = [net_x, 0.0, 0.0]
        add(t, "SUPERVISOR_STATE", st)
    for s in states:
        e = netrec.supervisor_event_t()
        e.header.t_us = int(s[0] * 1e6)
        e.to_name = s[1]
        e.reason = s[2]
        add(s[0], "SUPERVISOR_EVENT", e)
    with open(path, "wb") as f:
        for e in events:
            f.write(e)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
