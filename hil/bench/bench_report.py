#!/usr/bin/env python3
"""Plots of a netrec-bench session: called by `netrec-bench report` with the output folder that
holds summary.json and tension.csv; writes session.png, plateaus.png, fit.png, residuals.png,
noise_spectrum.png, allan.png, step_response.png and report.html next to them.
Usage: bench_report.py OUTDIR     (needs numpy + matplotlib: scripts/setup puts them in .venv)
"""
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(outdir):
    with open(os.path.join(outdir, "summary.json")) as f:
        summary = json.load(f)
    data = np.genfromtxt(os.path.join(outdir, "tension.csv"), delimiter=",", names=True)
    t, mv, force = data["t_s"], data["mv_per_v"], data["force_n"]
    cal = summary.get("calibration") or {}
    chz = summary.get("characterization") or {}
    images = []

    def save(fig, name, title):
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, name), dpi=90)
        plt.close(fig)
        images.append((name, title))

    fig, ax = plt.subplots(figsize=(10, 3.5))
    ax.plot(t, force if chz.get("ok") else mv, lw=0.6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("force [N]" if chz.get("ok") else "bridge [mV/V]")
    ax.set_title("session")
    save(fig, "session.png", "Whole session")

    if cal.get("plateaus"):
        fig, ax = plt.subplots(figsize=(10, 3.5))
        ax.plot(t, mv, lw=0.5, color="0.5")
        t0 = summary["session"].get("t0_us", None)
        base = cal["plateaus"][0]["t_begin_us"] - cal["points"][0]["t_begin_s"] * 1e6 if cal.get("points") else 0
        for p in cal["plateaus"]:
            a, b = (p["t_begin_us"] - base) * 1e-6, (p["t_end_us"] - base) * 1e-6
            ax.hlines(p["mean_mv_per_v"], a, b, colors="C3", lw=2)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("bridge [mV/V]")
        ax.set_title("detected plateaus (red)")
        del t0
        save(fig, "plateaus.png", "Plateaus")

    if cal.get("ok"):
        pts = cal["points"]
        x = np.array([p["mv_per_v"] for p in pts])
        y = np.array([p["reference_n"] for p in pts])
        res = np.array([p["residual_n"] for p in pts])
        c = cal["coefficients"]
        xs = np.linspace(x.min(), x.max(), 200)
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(x, y, "o", label="reference masses")
        ax.plot(xs, np.polyval(c[::-1], xs), "-", label="fit (degree %d)" % cal["degree"])
        ax.set_xlabel("bridge [mV/V]")
        ax.set_ylabel("reference force [N]")
        ax.legend()
        save(fig, "fit.png", "Calibration fit")
        fig, ax = plt.subplots(figsize=(6, 3.5))
        colors = ["C2" if p["direction"] == "loading" else ("C3" if p["direction"] == "unloading" else "C0") for p in pts]
        ax.scatter(y, res, c=colors)
        ax.axhline(0, color="0.5", lw=0.5)
        ax.set_xlabel("reference force [N]")
        ax.set_ylabel("residual [N]")
        ax.set_title("residuals (green loading, red unloading)")
        save(fig, "residuals.png", "Fit residuals")

    noise = chz.get("noise")
    if noise:
        psd = np.array(noise.get("psd_hz_n2_per_hz", []))
        if len(psd):
            fig, ax = plt.subplots(figsize=(6, 3.5))
            ax.semilogy(psd[1:, 0], psd[1:, 1])
            ax.set_xlabel("f [Hz]")
            ax.set_ylabel("PSD [N^2/Hz]")
            ax.set_title("noise spectrum (%.1f-%.1f s)" % (noise["t_begin_s"], noise["t_end_s"]))
            save(fig, "noise_spectrum.png", "Noise spectrum")
        if noise.get("allan"):
            al = np.array([[a["tau_s"], a["adev_n"]] for a in noise["allan"]])
            fig, ax = plt.subplots(figsize=(6, 3.5))
            ax.loglog(al[:, 0], al[:, 1], "o-")
            ax.set_xlabel("tau [s]")
            ax.set_ylabel("Allan deviation [N]")
            save(fig, "allan.png", "Allan deviation")

    steps = chz.get("steps") or []
    if steps and chz.get("ok"):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for st in steps:
            m = (t > st["t_step_s"] - 0.1) & (t < st["t_step_s"] + max(1.0, st["settling_time_s"] + 0.2))
            ax.plot(t[m] - st["t_step_s"], force[m], lw=0.8,
                    label="%.0f -> %.0f N, %.2f Hz" % (st["from_n"], st["to_n"], st["ringing_hz"] or 0))
        ax.set_xlabel("t - t_step [s]")
        ax.set_ylabel("force [N]")
        ax.legend()
        save(fig, "step_response.png", "Step response")

    def table(d):
        rows = "".join(
            "<tr><td>%s</td><td>%s</td></tr>" % (html.escape(str(k)), html.escape(json.dumps(v)))
            for k, v in d.items() if not isinstance(v, (list, dict)))
        return "<table>%s</table>" % rows

    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>netrec-bench report</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td{padding:2px 8px;border-bottom:1px solid #ddd}</style>",
             "</head><body><h1>netrec-bench report</h1>",
             "<h2>Session</h2>", table(summary["session"])]
    if cal:
        parts += ["<h2>Calibration</h2>", table(cal)]
    if chz:
        parts += ["<h2>Characterization</h2>", table(chz)]
        if noise:
            parts += ["<h3>Noise</h3>", table(noise)]
        for st in steps:
            parts += ["<h3>Step at %.3f s</h3>" % st["t_step_s"], table(st)]
        for sw in chz.get("encoder_sweeps") or []:
            parts += ["<h3>Encoder %d sweep</h3>" % sw["encoder"], table(sw)]
        parts += ["<h3>Flags</h3>", table(chz.get("flags", {}))]
    for name, title in images:
        parts.append("<h2>%s</h2><img src='%s'>" % (html.escape(title), name))
    parts.append("</body></html>")
    with open(os.path.join(outdir, "report.html"), "w") as f:
        f.write("\n".join(parts))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
