#!/usr/bin/python3
"""Deflection of the Timoshenko cantilever's neutral axis: nmmkit against the closed form.

Usage: /usr/bin/python3 examples/cantilever/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv written by `nmmkit run examples/cantilever/deck.lua --out OUT_DIR`
(the profile columns uy_y0_x*, and tip_uy), plots uy(x, 0) against Timoshenko & Goodier's
exact solution uy(x, 0) = P/(6EI) [(4 + 5ν) D² x / 4 + (3L − x) x²], prints the errors and
writes the figure.
"""
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

# The deck's constants (examples/cantilever/deck.lua).
L, D, E, NU, P = 48.0, 12.0, 3e7, 0.3, 1000.0
I = D**3 / 12


def uy_exact(x):
    """Timoshenko–Goodier deflection of the neutral axis y = 0 (m), positive up."""
    return P / (6 * E * I) * ((4 + 5 * NU) * D * D * x / 4 + (3 * L - x) * x * x)


def main():
    out_dir, figure = plot_common.args(__doc__)
    h = plot_common.read_history(out_dir)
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

    fig, (ax, ax_err) = plot_common.figure_pair()
    xx = [L * i / 400 for i in range(401)]
    ax.plot(xx, [1e3 * uy_exact(x) for x in xx], "-", color="k", lw=1.4,
            label="Timoshenko–Goodier exact uy(x, 0)")
    ax.plot([x for x, _ in pts], [1e3 * v for _, v in pts], "o", color="tab:red", ms=6, mfc="white",
            mew=1.5, label="nmmkit, neutral axis y = 0")
    plot_common.frame(ax, (-1, L + 1), "distance from the root x (m)", "vertical deflection uy (mm)",
                      f"Cantilever, end shear P = {P:g} N/m, plane stress"
                      + plot_common.dofs_suffix(out_dir))
    ax.legend(loc="upper left", fontsize=9)
    ax.text(0.98, 0.04, f"L = {L:g} m, D = {D:g} m, E = {E:g} Pa, ν = {NU:g}\n"
            f"exact tip deflection {1e3 * uy_exact(L):.3f} mm",
            transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5,
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})

    ax_err.axhline(0, color="k", lw=0.6)
    ax_err.plot([x for x, _ in errs], [e for _, e in errs], "o-", color="tab:red", ms=4, lw=1, mfc="white")
    plot_common.frame(ax_err, (-1, L + 1), "x (m)", "(uy nmmkit − exact) / exact (%)",
                      "deflection error along the axis")

    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
