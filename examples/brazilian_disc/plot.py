#!/usr/bin/python3
"""Brazilian disc: the wall force and the crack pattern, against P = pi D t st / 2.

Usage: /usr/bin/python3 examples/brazilian_disc/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv (F_bottom, F_top, sxx_c, broken) and the last particles / cracks
frames of OUT_DIR/vtk/brazilian_disc.pvd written by `nmmkit run
examples/brazilian_disc/deck.lua --out OUT_DIR`. Prints the peak force of the fixed bottom
wall against pi D t st / 2 (and against the flattened-disc value with Wang's factor k),
where and when the first links broke, and draws the disc (particles coloured by damage,
broken facets as lines: red tension, blue shear) and the force history.
"""
import math
import os
import sys

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

# The deck's constants (examples/brazilian_disc/deck.lua): diameter, thickness, strength,
# and the flats' half-angle (flat = 2 edges of the 64-gon each side).
D, T, ST = 0.1, 1.0, 10e6
ALPHA = 2 * math.pi * 2 / 64
P_BD = math.pi * D * T * ST / 2
# Wang et al. (2004), flattened Brazilian disc: st = k 2P/(pi D t) at the centre.
K_FLAT = ((2 * math.cos(ALPHA) ** 3 + math.cos(ALPHA) + math.sin(ALPHA) / ALPHA) ** 2
          / (8 * (math.cos(ALPHA) + math.sin(ALPHA) / ALPHA)) * ALPHA / math.sin(ALPHA))


def main():
    out_dir, figure = plot_common.args(__doc__)
    data = np.genfromtxt(os.path.join(out_dir, "history.csv"), delimiter=",", names=True)
    t_us = 1e6 * data["time"]
    fb, ft = data["F_bottom"], -data["F_top"]
    k = int(np.argmax(fb))
    print(f"pi D t st / 2 = {P_BD / 1e3:.1f} kN/m; flattened disc (alpha = {math.degrees(ALPHA):.2f} deg,"
          f" k = {K_FLAT:.4f}): {P_BD / K_FLAT / 1e3:.1f} kN/m")
    print(f"peak bottom-wall force {fb[k] / 1e3:.1f} kN/m at t = {t_us[k]:.0f} us: "
          f"{fb[k] / P_BD:.3f} x pi D t st / 2, {fb[k] * K_FLAT / P_BD:.3f} x the flattened-disc value")
    print(f"  top-wall force there {ft[k] / 1e3:.1f} kN/m")
    nb = np.nonzero(data["broken"] > 0)[0]
    if len(nb):
        i = nb[0]
        print(f"first broken link at t = {t_us[i]:.0f} us, bottom force {fb[i] / 1e3:.1f} kN/m "
              f"({fb[i] / P_BD:.3f} x), centre sxx {data['sxx_c'][i] / 1e6:.2f} MPa; "
              f"{int(data['broken'][-1])} broken at the end")

    cr = plot_common.last_frame(out_dir, "brazilian_disc", "cracks")
    seg, tb, mode = np.zeros((0, 2, 2)), np.zeros(0), np.zeros(0)
    if cr.GetNumberOfLines():
        cp = vtk_to_numpy(cr.GetPoints().GetData())[:, :2]
        seg = cp[plot_common.cells(cr, 2)]
        tb = vtk_to_numpy(cr.GetCellData().GetArray("time"))
        mode = vtk_to_numpy(cr.GetCellData().GetArray("mode"))
        mid = seg.mean(axis=1)
        r = np.hypot(mid[:, 0], mid[:, 1] - D / 2)
        for name, m in (("tension", 1), ("shear", 2)):
            s = mode == m
            if s.any():
                j = np.nonzero(s)[0][np.argmin(tb[s])]
                print(f"first {name} break at t = {1e6 * tb[j]:.0f} us, ({mid[j, 0]:.4f}, {mid[j, 1]:.4f}) m,"
                      f" {1e3 * r[j]:.1f} mm from the centre; {s.sum()} {name} links in all,"
                      f" within |x| < {1e3 * np.abs(mid[s, 0]).max():.1f} mm of the loaded diameter")
        # The main crack: the first 100 links to break (tests/pnmm_fracture/test_brazilian_disc
        # checks the same from its first link away from the flats).
        first = np.argsort(tb, kind="stable")[:100]
        print(f"the first {len(first)} broken links (to {1e6 * tb[first].max():.1f} us): mean |x| "
              f"{1e3 * np.abs(mid[first, 0]).mean():.1f} mm, mean distance from the centre "
              f"{1e3 * r[first].mean():.1f} mm, y from {mid[first, 1].min():.4f} to {mid[first, 1].max():.4f} m")

    pa = plot_common.last_frame(out_dir, "brazilian_disc", "particles")
    pts = vtk_to_numpy(pa.GetPoints().GetData())[:, :2]
    tri = pts[plot_common.cells(pa, 3)]
    damage = vtk_to_numpy(pa.GetCellData().GetArray("damage"))

    fig, (ax_d, ax_f) = plot_common.figure_pair()
    fig.set_size_inches(12, 5)
    ax_d.remove()
    ax_d = fig.add_subplot(1, 2, 1)
    ax_d.add_collection(PolyCollection(tri, array=damage, cmap="YlOrBr", edgecolors="none", clim=(0, 1)))
    ax_d.add_collection(LineCollection(seg[mode == 1], colors="red", lw=1.0))
    ax_d.add_collection(LineCollection(seg[mode == 2], colors="blue", lw=1.0))
    ax_d.set_xlim(-0.055, 0.055)
    ax_d.set_ylim(-0.003, D + 0.003)
    ax_d.set_aspect("equal")
    ax_d.axhline(0, color="k", lw=2)
    ax_d.axhline(D, color="k", lw=2)
    ax_d.set_xlabel("x (m)")
    ax_d.set_ylabel("y (m)")
    ax_d.set_title(f"t = {t_us[-1]:.0f} µs: broken facets (red tension, blue shear)", fontsize=10)

    ax_f.plot(t_us, fb / 1e3, label="bottom wall (fixed) F_y")
    ax_f.plot(t_us, ft / 1e3, lw=0.8, ls="--", label="top wall (moving) −F_y")
    ax_f.axhline(P_BD / 1e3, color="k", ls=":", lw=1, label="π D t σt / 2")
    ax_f.axhline(P_BD / K_FLAT / 1e3, color="g", ls=":", lw=1, label="flattened disc, / k")
    ax2 = ax_f.twinx()
    ax2.plot(t_us, data["broken"], "r-", lw=1.0, label="broken links")
    ax2.set_ylabel("broken links")
    plot_common.frame(ax_f, (0, t_us[-1]), "time (µs)", "wall force (kN/m)",
                      "wall forces" + plot_common.dofs_suffix(out_dir))
    l1, n1 = ax_f.get_legend_handles_labels()
    l2, n2 = ax2.get_legend_handles_labels()
    ax_f.legend(l1 + l2, n1 + n2, fontsize=8, loc="upper left")
    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
