#!/usr/bin/python3
"""Deflection of the Timoshenko cantilever's neutral axis: nmmkit against the closed form.

Usage: /usr/bin/python3 examples/cantilever/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv written by `nmmkit run examples/cantilever/deck.lua --out OUT_DIR`
(the profile columns uy_y0_x*, and tip_uy), plots uy(x, 0) against Timoshenko & Goodier's
exact solution uy(x, 0) = P/(6EI) [(4 + 5ν) D² x / 4 + (3L − x) x²], prints the errors and
writes the figure.
"""
import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The deck's constants (examples/cantilever/deck.lua).
L, D, E, NU, P = 48.0, 12.0, 3e7, 0.3, 1000.0
I = D**3 / 12


def uy_exact(x):
    """Timoshenko–Goodier deflection of the neutral axis y = 0 (m), positive up."""
    return P / (6 * E * I) * ((4 + 5 * NU) * D * D * x / 4 + (3 * L - x) * x * x)


def read_history(out_dir):
    """The last row of history.csv as {name: value}."""
    with open(os.path.join(out_dir, "history.csv"), newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        sys.exit(f"{out_dir}/history.csv has no data row")
    return {k: float(v) for k, v in zip(rows[0], rows[-1])}


def dofs(out_dir):
    try:
        with open(os.path.join(out_dir, "summary.json")) as f:
            return json.load(f)["counts"]["dofs"]
    except (OSError, KeyError, ValueError):
        return None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out_dir, figure = sys.argv[1], sys.argv[2]
    h = read_history(out_dir)
    pat = re.compile(r"uy_y0_x([0-9.]+)$")
    pts = sorted((float(m.group(1)), v) for k, v in h.items() if (m := pat.match(k)))
    if not pts:
        sys.exit("no 'uy_y0_x*' columns in history.csv: run the current examples/cantilever/deck.lua")

    tip = h.get("tip_uy")
    print(f"{'x (m)':>6} {'uy nmmkit (mm)':>15} {'exact (mm)':>11} {'error':>9}")
    errs = []
    for x, v in pts:
        ex = uy_exact(x)
        e = 100 * (v - ex) / ex if x > 0 else float("nan")
        if x > 0:
            errs.append((x, e))
        print(f"{x:6.1f} {1e3 * v:15.5f} {1e3 * ex:11.5f} {e:8.3f} %")
    if tip is not None:
        print(f"tip uy(L, 0) = {tip:.7f} m, exact {uy_exact(L):.7f} m, "
              f"error {100 * (tip - uy_exact(L)) / uy_exact(L):+.3f} %")

    fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})
    xx = [L * i / 400 for i in range(401)]
    ax.plot(xx, [1e3 * uy_exact(x) for x in xx], "-", color="k", lw=1.4,
            label="Timoshenko–Goodier exact uy(x, 0)")
    ax.plot([x for x, _ in pts], [1e3 * v for _, v in pts], "o", color="tab:red", ms=6, mfc="white",
            mew=1.5, label="nmmkit, neutral axis y = 0")
    ax.set_xlim(-1, L + 1)
    ax.set_xlabel("distance from the root x (m)")
    ax.set_ylabel("vertical deflection uy (mm)")
    n = dofs(out_dir)
    ax.set_title(f"Cantilever, end shear P = {P:g} N/m, plane stress" + (f" ({n} dofs)" if n else ""))
    ax.grid(True, lw=0.4, alpha=0.6)
    ax.legend(loc="upper left", fontsize=9)
    ax.text(0.98, 0.04, f"L = {L:g} m, D = {D:g} m, E = {E:g} Pa, ν = {NU:g}\n"
            f"exact tip deflection {1e3 * uy_exact(L):.3f} mm",
            transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5,
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})

    ax_err.axhline(0, color="k", lw=0.6)
    ax_err.plot([x for x, _ in errs], [e for _, e in errs], "o-", color="tab:red", ms=4, lw=1, mfc="white")
    ax_err.set_xlim(-1, L + 1)
    ax_err.set_xlabel("x (m)")
    ax_err.set_ylabel("(uy nmmkit − exact) / exact (%)")
    ax_err.set_title("deflection error along the axis")
    ax_err.grid(True, lw=0.4, alpha=0.6)

    fig.tight_layout()
    fig.savefig(figure, dpi=110)
    print(f"wrote {figure}")


if __name__ == "__main__":
    main()
