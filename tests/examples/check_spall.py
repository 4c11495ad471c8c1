#!/usr/bin/python3
"""Spalling bar: the spall position of a run of examples/spalling_bar/deck.lua against
delta = st lambda / (2 s0), measured from the run's outputs as examples/spalling_bar/plot.py
measures it (README, "Result").

Usage: /usr/bin/python3 tests/examples/check_spall.py OUT_DIR TOLERANCE

Reads the last cracks and particles frames of OUT_DIR/vtk/spalling_bar.pvd and checks,
each within TOLERANCE (relative) of delta:
  * the first broken links (the cracks .vtp cells with the earliest `time`): the mean
    distance of their midpoints from the free end;
  * the first spall plane: the thickness (area / H) of the fragment at the free end
    (particles .vtp, block_id; fragments under 1 cm thick, loose particles, are left out).
Exits 1 (and says why) when a check fails or nothing broke.
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk

# The deck's constants and default load (examples/spalling_bar/deck.lua, as plot.py).
H, E, RHO, ST = 0.1, 60e9, 2650.0, 10e6
C = math.sqrt(E / RHO)
S0, TAU = 25e6, 0.5 / C
DELTA = ST * C * TAU / (2 * S0)  # 0.100 m


def last_frame(out_dir, part):
    pvd = os.path.join(out_dir, "vtk", "spalling_bar.pvd")
    files = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet") if f"_{part}_" in d.get("file")]
    if not files:
        sys.exit(f"FAIL: {pvd} lists no {part} frame")
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(out_dir, "vtk", files[-1]))
    r.Update()
    return r.GetOutput()


def cell_points(poly, cells, i):
    ids = vtk.vtkIdList()
    cells.GetCellAtId(i, ids)
    return [poly.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out_dir, tol = sys.argv[1], float(sys.argv[2])

    pa = last_frame(out_dir, "particles")
    L = max(pa.GetPoint(i)[0] for i in range(pa.GetNumberOfPoints()))

    cr = last_frame(out_dir, "cracks")
    lines = cr.GetLines()
    if lines.GetNumberOfCells() == 0:
        sys.exit("FAIL: no broken link: the run did not spall")
    time = cr.GetCellData().GetArray("time")
    t = [time.GetValue(i) for i in range(lines.GetNumberOfCells())]
    t_first = min(t)
    first = [L - sum(p[0] for p in cell_points(cr, lines, i)) / 2 for i in range(len(t)) if t[i] == t_first]
    first_mean = sum(first) / len(first)

    polys = pa.GetPolys()
    block = pa.GetCellData().GetArray("block_id")
    blocks = {}  # block id -> [area, sum of area * centroid x]
    for i in range(polys.GetNumberOfCells()):
        (x0, y0, _), (x1, y1, _), (x2, y2, _) = cell_points(pa, polys, i)
        a = 0.5 * abs((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
        b = blocks.setdefault(int(block.GetValue(i)), [0.0, 0.0])
        b[0] += a
        b[1] += a * (x0 + x1 + x2) / 3
    frags = sorted(((ax / a, a / H) for a, ax in blocks.values() if a / H > 0.01), reverse=True)
    if len(frags) < 2:
        sys.exit(f"FAIL: {len(frags)} fragment(s): nothing spalled off the free end "
                 f"({len(t)} broken links, the first {len(first)} at {1e6 * t_first:.1f} us)")
    plane = frags[0][1]

    print(f"delta = st lambda / (2 s0) = {DELTA:.4f} m; L = {L:.4f} m")
    print(f"first broken links: {len(first)} at t = {1e6 * t_first:.1f} us, {min(first):.4f}-{max(first):.4f} m "
          f"from the free end, mean {first_mean:.4f} m ({100 * (first_mean / DELTA - 1):+.1f} %)")
    print(f"first spall plane (free-end fragment area / H): {plane:.4f} m ({100 * (plane / DELTA - 1):+.1f} %); "
          f"{len(frags)} fragments, {len(t)} broken links")
    failed = False
    for name, value in (("first broken links (mean)", first_mean), ("first spall plane", plane)):
        if abs(value / DELTA - 1) > tol:
            print(f"FAIL: {name} at {value:.4f} m, not within {100 * tol:g} % of delta = {DELTA:.4f} m")
            failed = True
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
