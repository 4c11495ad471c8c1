"""What the examples' plot scripts (examples/<case>/plot.py) share: the command line, reading
the run's output (history.csv, summary.json) and the two-panel figure.

A script imports it after putting the examples folder on sys.path from its own __file__, so
that it runs from any working directory:

    sys.dont_write_bytecode = True  # no __pycache__ in the source tree
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import plot_common  # noqa: E402
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def args(doc):
    """(OUT_DIR, FIGURE.png) from the command line; exits with the script's doc otherwise."""
    if len(sys.argv) != 3:
        sys.exit(doc)
    return sys.argv[1], sys.argv[2]


def read_history(out_dir):
    """The last row of history.csv as {name: value}."""
    with open(os.path.join(out_dir, "history.csv"), newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        sys.exit(f"{out_dir}/history.csv has no data row")
    return {k: float(v) for k, v in zip(rows[0], rows[-1])}


def dofs(out_dir):
    """The number of dofs from summary.json, or None where it cannot be read."""
    try:
        with open(os.path.join(out_dir, "summary.json")) as f:
            return json.load(f)["counts"]["dofs"]
    except (OSError, KeyError, ValueError):
        return None


def dofs_suffix(out_dir):
    """' (N dofs)' for a title, or '' where summary.json gives no count."""
    n = dofs(out_dir)
    return f" ({n} dofs)" if n else ""


def figure_pair():
    """The figure and its two panels: (fig, (ax, ax_err)), the result wider than the error."""
    return plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})


def frame(ax, xlim, xlabel, ylabel, title):
    """Sets a panel's x range (a pair), axis labels and title, and draws its grid."""
    ax.set_xlim(*xlim)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, lw=0.4, alpha=0.6)


def save(fig, figure):
    """Lays out the figure, writes it to the path `figure` and says so."""
    fig.tight_layout()
    fig.savefig(figure, dpi=110)
    print(f"wrote {figure}")


def last_frame(out_dir, deck_name, part):
    """The vtkPolyData of the last `part` ('particles' or 'cracks') frame of a run's
    vtk/<deck_name>.pvd (PNMM examples; needs Debian's python3-vtk)."""
    import xml.etree.ElementTree as ET

    import vtk

    pvd = os.path.join(out_dir, "vtk", f"{deck_name}.pvd")
    files = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet") if f"_{part}_" in d.get("file")]
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(out_dir, "vtk", files[-1]))
    r.Update()
    return r.GetOutput()


def cells(poly, n):
    """The (cells, n) point indices of a polydata's polygons (n = 3) or lines (n = 2)."""
    import numpy as np
    from vtk.util.numpy_support import vtk_to_numpy

    arr = poly.GetPolys() if n == 3 else poly.GetLines()
    if arr.GetNumberOfCells() == 0:
        return np.zeros((0, n), dtype=int)
    return vtk_to_numpy(arr.GetData()).reshape(-1, n + 1)[:, 1:]
