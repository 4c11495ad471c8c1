"""Tunnel rockburst figure: the near field at the end of the run (particles coloured by
speed, the rock mass grey, broken links black) and the run's histories.

    /usr/bin/python3 examples/tunnel_rockburst/plot.py OUT_DIR FIGURE.png
    /usr/bin/python3 examples/tunnel_rockburst/plot.py OUT_a OUT_b OUT_c FIGURE.png

With one output folder: the near field and the histories (broken links by mode, the
free-field stress against the input pulse). With several (the cases side by side): the
near field of each, at its last frame, titled with its burst measures.
"""
import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

DECK = "tunnel_rockburst"
VIEW = 2.6  # m: the half width of the near-field view


def near_field(ax, out_dir):
    """Particles (speed colour, rock mass grey) and broken links of the last frame."""
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    parts = plot_common.last_frame(out_dir, DECK, "particles")
    pts = vtk_to_numpy(parts.GetPoints().GetData())[:, :2]
    tri = plot_common.cells(parts, 3)
    cd = parts.GetCellData()
    vel = vtk_to_numpy(cd.GetArray("velocity"))[:, :2] if cd.GetArray("velocity") else None
    if vel is None:  # point data on the particle's corners
        v = vtk_to_numpy(parts.GetPointData().GetArray("velocity"))[:, :2]
        vel = v[tri].mean(axis=1)
    speed = np.linalg.norm(vel, axis=1)
    polys = pts[tri]
    keep = (np.abs(polys[:, :, 0]).max(axis=1) < VIEW) & (np.abs(polys[:, :, 1]).max(axis=1) < VIEW)
    ejection = summary.get("fragments", {}).get("ejection_speed_m_s", 1.0)
    moving = speed > ejection
    rock = PolyCollection(polys[keep & ~moving], facecolor="0.82", edgecolor="none")
    ax.add_collection(rock)
    pc = PolyCollection(polys[keep & moving], cmap="inferno_r", edgecolor="none")
    pc.set_array(speed[keep & moving])
    pc.set_clim(ejection, max(4 * ejection, np.percentile(speed[moving], 98) if moving.any() else 1))
    ax.add_collection(pc)
    cracks = plot_common.last_frame(out_dir, DECK, "cracks")
    if cracks.GetNumberOfCells() > 0:
        cp = vtk_to_numpy(cracks.GetPoints().GetData())[:, :2]
        ax.add_collection(LineCollection(cp[plot_common.cells(cracks, 2)], colors="k", linewidths=0.5))
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(t), np.sin(t), color="tab:blue", lw=0.6, ls="--")
    ax.set_xlim(-VIEW, VIEW)
    ax.set_ylim(-VIEW, VIEW)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return pc, summary


def burst_line(summary):
    f = summary.get("fragments", {})
    ej = f.get("ejected", {})
    c = summary["counts"]
    return (f"broken links {c['broken_links_tension']} tension + {c['broken_links_shear']} shear; "
            f"ejected {ej.get('mass_kg', 0):.0f} kg, fastest {ej.get('max_speed_m_s', 0):.1f} m/s")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    outs, figure = sys.argv[1:-1], sys.argv[-1]
    if len(outs) == 1:
        fig, (ax, ax_h) = plot_common.figure_pair()
        pc, summary = near_field(ax, outs[0])
        fig.colorbar(pc, ax=ax, label="speed (m/s)", shrink=0.8)
        ax.set_title(f"{summary.get('title', DECK)}\n{burst_line(summary)}", fontsize=8)
        import csv
        with open(os.path.join(outs[0], "history.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        t = np.array([float(r["time"]) for r in rows]) * 1e3
        for key, label in (("broken_tension", "tension"), ("broken_shear", "shear")):
            ax_h.plot(t, [float(r[key]) for r in rows], label=f"broken links, {label}")
        ax_h.set_ylabel("broken links")
        ax2 = ax_h.twinx()
        ax2.plot(t, [float(r["sxx_free"]) / 1e6 for r in rows], color="tab:green", lw=0.8,
                 label="σxx free field (-4, -4)")
        ax2.set_ylabel("σxx at (-4, -4) m (MPa)")
        ax_h.legend(loc="upper left", fontsize=8)
        ax2.legend(loc="lower right", fontsize=8)
        plot_common.frame(ax_h, (t[0], t[-1]), "time (ms)", "broken links", "fracture and the pulse")
    else:
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(outs), figsize=(4.4 * len(outs) + 0.8, 4.8))
        for ax, out in zip(np.atleast_1d(axes), outs):
            pc, summary = near_field(ax, out)
            ax.set_title(f"{summary.get('title', DECK).split(', ', 1)[-1]}\n{burst_line(summary)}", fontsize=8)
        fig.subplots_adjust(left=0.05, right=0.9, wspace=0.3)
        fig.colorbar(pc, cax=fig.add_axes([0.92, 0.15, 0.012, 0.7]), label="speed (m/s)")
        fig.savefig(figure, dpi=110)
        print(f"wrote {figure}")
        return
    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
