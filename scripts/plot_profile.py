#!/usr/bin/env python3
"""Draws a netrec-plan profile (JSON file from netrec-plan) into a PNG.

Usage: plot_profile.py PLAN.json OUT.png   (netrec-plan --plot calls it with the .venv python)
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1], encoding="utf-8") as f:
        plan = json.load(f)
    s = plan["samples"]
    t = [x["t"] for x in s]
    rows = [("p", "position [m]"), ("v", "velocity [m/s]"), ("a", "acceleration [m/s²]"), ("j", "jerk [m/s³]")]
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(7, 8))
    for ax, (key, label) in zip(axes, rows):
        ax.plot(t, [x[key] for x in s], lw=1.8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    title = f"along-track profile, T = {plan['duration_s']:g} s"
    if "r0" in plan:
        title += f", r0 = {plan['r0']:.1f} m, net start {plan['net_start']:.1f} m, rc = {plan['catch_point']:g} m"
    axes[0].set_title(title, fontsize=10)
    axes[-1].set_xlabel("t - t0 [s]")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
