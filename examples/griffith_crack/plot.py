#!/usr/bin/python3
"""Opening of the Griffith crack: nmmkit against the closed form.

Usage: /usr/bin/python3 examples/griffith_crack/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv written by `nmmkit run examples/griffith_crack/deck.lua --out OUT_DIR`
(the columns uy_top_x* and uy_bot_x*, 1 µm above and below the crack), plots the opening
δ(x) = uy(x, 0+) − uy(x, 0−) against the infinite-plate solution
δ(x) = 4σ(1 − ν²)/E · sqrt(a² − x²), prints the errors and writes the figure.
"""
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

# The deck's constants (examples/griffith_crack/deck.lua).
A, SIGMA, E, NU = 1.0, 1e6, 10e9, 0.25


def opening_exact(x):
    """Plane-strain opening of a crack of half-length A under remote tension (m)."""
    return 4 * SIGMA * (1 - NU * NU) / E * math.sqrt(max(A * A - x * x, 0.0))


def side(h, face):
    pat = re.compile(r"uy_" + face + r"_x([-+0-9.]+)$")
    return {float(m.group(1)): v for k, v in h.items() if (m := pat.match(k))}


def main():
    out_dir, figure = plot_common.args(__doc__)
    h = plot_common.read_history(out_dir)
    top, bot = side(h, "top"), side(h, "bot")
    xs = sorted(set(top) & set(bot))
    if not xs:
        sys.exit("no 'uy_top_x*'/'uy_bot_x*' columns in history.csv: "
                 "run the current examples/griffith_crack/deck.lua")

    print(f"{'x (m)':>7} {'δ nmmkit (mm)':>14} {'exact (mm)':>11} {'error':>9}")
    delta, errs = [], []
    for x in xs:
        d = top[x] - bot[x]
        ex = opening_exact(x)
        e = 100 * (d - ex) / ex
        delta.append(d)
        errs.append(e)
        print(f"{x:7.3f} {1e3 * d:14.5f} {1e3 * ex:11.5f} {e:8.2f} %")
    if "uy_top_face" in h and "uy_bottom_face" in h:
        d0 = h["uy_top_face"] - h["uy_bottom_face"]
        print(f"centre opening {d0:.5e} m, exact {opening_exact(0):.5e} m, "
              f"error {100 * (d0 - opening_exact(0)) / opening_exact(0):+.2f} %; "
              f"mid-plane shift (uy+ + uy-)/2 = {(h['uy_top_face'] + h['uy_bottom_face']) / 2:.3e} m")

    fig, (ax, ax_err) = plot_common.figure_pair()
    xx = [A * (-1 + 2 * i / 800) for i in range(801)]
    ax.plot(xx, [1e3 * opening_exact(x) for x in xx], "-", color="k", lw=1.4,
            label="Griffith (infinite plate): 4σ(1−ν²)/E·√(a²−x²)")
    ax.plot(xs, [1e3 * d for d in delta], "o", color="tab:blue", ms=6, mfc="white", mew=1.5,
            label="nmmkit: δ = uy(x, +1 µm) − uy(x, −1 µm)")
    ax.plot(xs, [1e3 * top[x] for x in xs], "^", color="tab:green", ms=4,
            label="nmmkit: uy of the upper face")
    ax.plot(xs, [1e3 * bot[x] for x in xs], "v", color="tab:orange", ms=4,
            label="nmmkit: uy of the lower face")
    ax.axhline(0, color="0.5", lw=0.6)
    plot_common.frame(ax, (-1.1 * A, 1.1 * A),
                      "position along the crack x (m)  [half-length a = 1 m]",
                      "displacement / opening (mm)",
                      f"Griffith crack, σ = {SIGMA / 1e6:g} MPa, plane strain"
                      + plot_common.dofs_suffix(out_dir))
    ax.legend(loc="upper center", fontsize=8, ncol=2)
    ymax = 1e3 * opening_exact(0)
    ax.set_ylim(-0.7 * ymax, 1.5 * ymax)

    # The points next to the tips lie inside the element holding the tip, where the
    # opening is far off (see the README); show them clipped, with their value.
    lo, hi = -12.0, 6.0
    ax_err.axhline(0, color="k", lw=0.6)
    ax_err.plot(xs, [min(max(e, lo), hi) for e in errs], "o-", color="tab:blue", ms=4, lw=1, mfc="white")
    for x, e in zip(xs, errs):
        if e < lo or e > hi:
            y = lo if e < lo else hi
            ax_err.plot([x], [y], "v" if e < lo else "^", color="tab:red", ms=7)
            ax_err.annotate(f"{e:.0f} %", (x, y), xytext=(-4 if x > 0 else 4, 8 if e < lo else -14),
                            textcoords="offset points", ha="right" if x > 0 else "left",
                            fontsize=8, color="tab:red")
    ax_err.set_ylim(lo - 1, hi + 1)
    plot_common.frame(ax_err, (-1.1 * A, 1.1 * A), "x (m)", "(δ nmmkit − Griffith) / Griffith (%)",
                      "opening error")

    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
