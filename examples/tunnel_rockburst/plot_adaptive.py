"""The adaptive near field growing (-D adaptive=1): the particles present (the elements
that became PNMM) at four times, coloured by damage, and the PNMM area and broken links
over time against the run with the ring drawn in advance.

    /usr/bin/python3 examples/tunnel_rockburst/plot_adaptive.py OUT_ADAPTIVE OUT_DRAWN FIGURE.png
"""
import os
import sys
import xml.etree.ElementTree as ET

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

DECK = "tunnel_rockburst"
VIEW = 2.3  # m: half width of the near-field view
TIMES = (2.0e-3, 2.5e-3, 3.0e-3, 4.5e-3)  # s


def particle_frame(out_dir, t):
    """The particle frame whose time is nearest t, and its time."""
    pvd = os.path.join(out_dir, "vtk", f"{DECK}.pvd")
    frames = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")
              if "_particles_" in d.get("file")]
    time, name = min(frames, key=lambda f: abs(f[0] - t))
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(out_dir, "vtk", name))
    r.Update()
    return r.GetOutput(), time


def history(out_dir):
    """Every row of history.csv as {name: array}."""
    data = np.genfromtxt(os.path.join(out_dir, "history.csv"), delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def main(adaptive, drawn, figure):
    fig = plt.figure(figsize=(12.5, 6.2))
    grid = fig.add_gridspec(2, 3, width_ratios=[1, 1, 1.9])
    for i, t in enumerate(TIMES):
        ax = fig.add_subplot(grid[i // 2, i % 2])
        poly, time = particle_frame(adaptive, t)
        ax.add_patch(plt.Circle((0, 0), 2.0, fill=False, ls="--", lw=0.8, color="0.4"))
        ax.add_patch(plt.Circle((0, 0), 1.0, fill=False, lw=0.8, color="k"))
        if poly.GetNumberOfCells() > 0:
            pts = vtk_to_numpy(poly.GetPoints().GetData())[:, :2]
            tri = plot_common.cells(poly, 3)
            damage = vtk_to_numpy(poly.GetCellData().GetArray("damage"))
            pc = PolyCollection(pts[tri], array=damage, cmap="inferno_r", clim=(0, 1), edgecolors="none")
            ax.add_collection(pc)
        ax.set_xlim(-VIEW, VIEW)
        ax.set_ylim(-VIEW, VIEW)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"t = {time * 1e3:.1f} ms: {poly.GetNumberOfCells()} particles", fontsize=9)
    ax = fig.add_subplot(grid[:, 2])
    h_a, h_d = history(adaptive), history(drawn)
    ring_area = np.pi * (2.0**2 - 1.0**2)
    ax.plot(h_a["time"] * 1e3, h_a["pnmm_area"] / ring_area, "C0-", label="PNMM area / ring area (adaptive)")
    ax.plot(h_a["time"] * 1e3, h_a["broken"] / max(h_d["broken"].max(), 1), "C1-", label="broken links (adaptive)")
    ax.plot(h_d["time"] * 1e3, h_d["broken"] / max(h_d["broken"].max(), 1), "C1--", label="broken links (ring drawn)")
    plot_common.frame(ax, (h_a["time"][0] * 1e3, h_a["time"][-1] * 1e3), "t (ms)",
                      "fraction (broken: of the drawn run's final count)", "the near field grows where rock fails")
    ax.legend(fontsize=8, loc="upper left")
    plot_common.save(fig, figure)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
