#!/usr/bin/python3
"""Spalling bar: where the reflected tension breaks the bar, against delta = st lambda / (2 s0).

Usage: /usr/bin/python3 examples/spalling_bar/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv, summary.json and the last particles / cracks frames of
OUT_DIR/vtk/spalling_bar.pvd written by `nmmkit run examples/spalling_bar/deck.lua --out
OUT_DIR`. Prints the predicted spall distance from the free end, the distance of the first
broken links (cracks .vtp, the earliest `time`) and the thickness of each fragment cut off
the free end (particles .vtp, block_id: fragment area / bar height), and draws the broken
bar (particles coloured by damage, broken facets as lines) and the histories.
"""
import math
import os
import sys

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402
from plot_common import plt  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

# The deck's constants and default load (examples/spalling_bar/deck.lua): a run with other
# -D s0= or -D tau= needs them changed here. L is read from the particles.
H, E, RHO, ST = 0.1, 60e9, 2650.0, 10e6
C = math.sqrt(E / RHO)
S0, TAU = 25e6, 0.5 / C


def history(out_dir):
    data = np.genfromtxt(os.path.join(out_dir, "history.csv"), delimiter=",", names=True)
    return {k: data[k] for k in data.dtype.names}


def main():
    out_dir, figure = plot_common.args(__doc__)
    s0, tau = S0, TAU
    h = history(out_dir)
    pa = plot_common.last_frame(out_dir, "spalling_bar", "particles")
    pts = vtk_to_numpy(pa.GetPoints().GetData())[:, :2]
    L = round(float(pts[:, 0].max()), 3)
    lam = C * tau
    s_in = -h["sxx_mid"].min()  # the incident peak as it passes mid-bar
    pred = ST * lam / (2 * s0)
    pred_in = ST * lam / (2 * s_in)
    print(f"c = {C:.1f} m/s, lambda = c tau = {lam:.3f} m, s0 = {s0 / 1e6:g} MPa, st = {ST / 1e6:g} MPa")
    print(f"predicted spall distance from the free end: delta = st lambda / (2 s0) = {pred:.4f} m"
          f" (with the incident peak at mid-bar, {s_in / 1e6:.2f} MPa: {pred_in:.4f} m)")

    cr = plot_common.last_frame(out_dir, "spalling_bar", "cracks")
    fig, (ax_b, ax_h) = plt.subplots(2, 1, figsize=(11, 7.2), gridspec_kw={"height_ratios": [1, 1.5]})
    if cr.GetNumberOfLines():
        cp = vtk_to_numpy(cr.GetPoints().GetData())[:, :2]
        seg = cp[plot_common.cells(cr, 2)]
        t = vtk_to_numpy(cr.GetCellData().GetArray("time"))
        dist = L - seg.mean(axis=1)[:, 0]
        first = t == t.min()
        print(f"first broken links: t = {1e6 * t.min():.1f} us (reflected front at delta: "
              f"{1e6 * (L + pred) / C:.1f} us), {first.sum()} links at {dist[first].min():.4f}-"
              f"{dist[first].max():.4f} m from the free end (mean {dist[first].mean():.4f} m)")
        print(f"broken links in all: {len(t)}, from {dist.min():.4f} to {dist.max():.4f} m from the free end")
    else:
        seg, t = np.zeros((0, 2, 2)), np.zeros(0)
        print("no broken link")

    tri = pts[plot_common.cells(pa, 3)]
    damage = vtk_to_numpy(pa.GetCellData().GetArray("damage"))
    block = vtk_to_numpy(pa.GetCellData().GetArray("block_id"))
    area = 0.5 * np.abs((tri[:, 1, 0] - tri[:, 0, 0]) * (tri[:, 2, 1] - tri[:, 0, 1])
                        - (tri[:, 2, 0] - tri[:, 0, 0]) * (tri[:, 1, 1] - tri[:, 0, 1]))
    cx = tri.mean(axis=1)[:, 0]
    frags = []
    for b in np.unique(block):
        s = block == b
        if area[s].sum() / H > 0.01:  # fragments at least 1 cm thick (no loose particles)
            frags.append((cx[s].mean(), area[s].sum() / H))
    frags.sort(reverse=True)
    edge = L
    print("fragments from the free end (thickness = area / H):")
    for k, (_, thick) in enumerate(frags):
        print(f"  {k + 1}: {thick:.4f} m, spall plane at {L - edge + thick:.4f} m from the free end"
              if k < len(frags) - 1 else f"  {k + 1}: {thick:.4f} m (the rest of the bar)")
        edge -= thick

    x0 = max(0.0, L - 0.45)
    ax_b.add_collection(PolyCollection(tri, array=damage, cmap="viridis", edgecolors="none", clim=(0, 1)))
    ax_b.add_collection(LineCollection(seg, colors="red", lw=0.8))
    ax_b.axvline(L - pred, color="w", ls="--", lw=1.2)
    ax_b.set_xlim(x0, L + 0.005)
    ax_b.set_ylim(-0.005, H + 0.005)
    ax_b.set_aspect("equal")
    ax_b.set_xlabel("x (m)   [dashed: predicted first spall plane L − δ]")
    ax_b.set_title(f"spalling bar at t = {1e6 * h['time'][-1]:.0f} µs: particles by damage, broken facets red"
                   + plot_common.dofs_suffix(out_dir))

    t_us = 1e6 * h["time"]
    ax_h.plot(t_us, h["sxx_mid"] / 1e6, label=f"σxx at x = {L / 2:g} m (mid-bar)")
    ax_h.plot(t_us, h["sxx_spall"] / 1e6, label=f"σxx at x = {L - 0.15:g} m")
    ax_h.plot(t_us, h["vx_free"], label="vx at the free end (m/s)")
    ax_h.axhline(ST / 1e6, color="k", ls=":", lw=0.8)
    ax2 = ax_h.twinx()
    ax2.plot(t_us, h["broken"], "k-", lw=1.2, label="broken links")
    ax2.set_ylabel("broken links")
    plot_common.frame(ax_h, (0, t_us[-1]), "time (µs)", "stress (MPa) / velocity (m/s)",
                      f"histories: σ0 = {s0 / 1e6:g} MPa, λ = {lam:.2f} m, dotted σt")
    l1, n1 = ax_h.get_legend_handles_labels()
    l2, n2 = ax2.get_legend_handles_labels()
    ax_h.legend(l1 + l2, n1 + n2, fontsize=8, loc="lower left")
    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
