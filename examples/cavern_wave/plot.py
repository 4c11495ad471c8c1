#!/usr/bin/python3
"""Cavern wave: displacement and velocity histories above the cavern, with the P-wave arrivals.

Usage: /usr/bin/python3 examples/cavern_wave/plot.py OUT_DIR FIGURE.png [OTHER_OUT_DIR ...]

Reads OUT_DIR/history.csv written by `nmmkit run examples/cavern_wave/deck.lua --out OUT_DIR`
(columns uy_10m, uy_20m, uy_top, vy_10m, vy_20m, vy_top), plots uy(t) and vy(t) at the three
monitors with vertical lines at the predicted arrival (d - 3 m) / c_p, prints the measured
arrivals (onset: first time |vy| > 1 % of its peak at that point; peak: the time of the
largest |vy|, predicted (d - 3 m) / c_p + 1 ms, the pulse rise time) and writes the figure.
Further OTHER_OUT_DIR runs (e.g. -D scheme=explicit or -D viscous=0) are drawn dashed on top
and printed too.
"""
import csv
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

# The deck's constants (examples/cavern_wave/deck.lua).
E, NU, RHO, R = 10e9, 0.25, 2500.0, 3.0
RISE = 1e-3  # the pressure pulse peaks at 1 ms
CP = math.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU) * RHO))
MONITORS = [("10m", 10.0, "tab:blue"), ("20m", 20.0, "tab:green"), ("top", 30.0, "tab:red")]
ONSET = 0.01  # the onset criterion: |vy| above 1 % of its peak


def read_columns(out_dir):
    """history.csv as {name: [values]}."""
    with open(os.path.join(out_dir, "history.csv"), newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        sys.exit(f"{out_dir}/history.csv has no data row")
    cols = {k: [float(r[i]) for r in rows[1:]] for i, k in enumerate(rows[0])}
    missing = [f"{q}_{tag}" for tag, _, _ in MONITORS for q in ("uy", "vy") if f"{q}_{tag}" not in cols]
    if missing:
        sys.exit(f"no {', '.join(missing)} in {out_dir}/history.csv: run examples/cavern_wave/deck.lua")
    return cols


def run_label(out_dir):
    """'newmark, dt = 5e-05 s (FOLDER)' from summary.json, or the folder name."""
    try:
        with open(os.path.join(out_dir, "summary.json")) as f:
            st = json.load(f)["stages"][-1]
        label = f"{st['scheme']}, dt = {st['dt']:.3g} s"
    except (OSError, KeyError, IndexError, ValueError):
        return os.path.basename(os.path.normpath(out_dir))
    return f"{label} ({os.path.basename(os.path.normpath(out_dir))})"


def arrivals(t, vy):
    """(onset, peak time, peak vy): onset the first time |vy| > ONSET * max|vy|."""
    k = max(range(len(t)), key=lambda i: abs(vy[i]))
    if vy[k] == 0:
        return math.nan, math.nan, 0.0
    onset = next(t[i] for i in range(len(t)) if abs(vy[i]) > ONSET * abs(vy[k]))
    return onset, t[k], vy[k]


def report(out_dir, cols):
    print(f"{out_dir} ({run_label(out_dir)}), c_p = {CP:.1f} m/s, onset: |vy| > {100 * ONSET:g} % of peak")
    print(f"{'monitor':8} {'(d-3)/c_p':>10} {'onset':>8} {'error':>7} {'+1 ms':>8} {'vy peak at':>10}"
          f" {'error':>7} {'peak vy':>9} {'peak uy':>9}")
    t = cols["time"]
    for tag, d, _ in MONITORS:
        pred = (d - R) / CP
        onset, tpk, vpk = arrivals(t, cols[f"vy_{tag}"])
        upk = max(cols[f"uy_{tag}"], key=abs)
        print(f"{tag:8} {1e3 * pred:8.3f}ms {1e3 * onset:6.3f}ms {1e3 * (onset - pred):+6.3f}"
              f" {1e3 * (pred + RISE):6.3f}ms {1e3 * tpk:8.3f}ms {1e3 * (tpk - pred - RISE):+6.3f}"
              f" {vpk:7.4f}m/s {1e3 * upk:7.4f}mm")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out_dir, figure, others = sys.argv[1], sys.argv[2], sys.argv[3:]
    runs = [(d, read_columns(d)) for d in [out_dir] + others]
    for d, cols in runs:
        report(d, cols)

    fig, (ax_u, ax_v) = plot_common.figure_pair()
    t_end = max(cols["time"][-1] for _, cols in runs)
    for n, (d, cols) in enumerate(runs):
        t_ms = [1e3 * x for x in cols["time"]]
        style = dict(lw=1.4) if n == 0 else dict(lw=0.9, ls=["--", ":", "-."][(n - 1) % 3])
        for tag, dist, colour in MONITORS:
            label = f"y = {dist:g} m" if n == 0 else None
            ax_u.plot(t_ms, [1e3 * u for u in cols[f"uy_{tag}"]], color=colour, label=label, **style)
            ax_v.plot(t_ms, cols[f"vy_{tag}"], color=colour, label=label, **style)
        ax_u.plot([], [], color="k", label=run_label(d), **style)  # one key entry per run
    for ax in (ax_u, ax_v):
        for tag, dist, colour in MONITORS:
            pred = 1e3 * (dist - R) / CP
            ax.axvline(pred, color=colour, lw=0.8, ls=":")
            ax.axvline(pred + 1e3 * RISE, color=colour, lw=0.5, ls="-.", alpha=0.6)
        ax.axhline(0, color="k", lw=0.5)
    plot_common.frame(ax_u, (0, 1e3 * t_end), "time (ms)   [dotted: (d − 3 m)/c_p, dash-dot: + 1 ms]",
                      "vertical displacement uy (mm)",
                      f"cavern wave: uy above the crown, c_p = {CP:.0f} m/s" + plot_common.dofs_suffix(out_dir))
    ax_u.legend(fontsize=8, loc="upper right")
    plot_common.frame(ax_v, (0, 1e3 * t_end), "time (ms)", "vertical velocity vy (m/s)",
                      "vy at the monitors")
    ax_v.legend(fontsize=8, loc="upper right")
    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
