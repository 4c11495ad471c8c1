#!/usr/bin/python3
"""Hoop stress around the Kirsch tunnel: nmmkit against the closed form.

Usage: /usr/bin/python3 examples/kirsch/plot.py OUT_DIR FIGURE.png

Reads OUT_DIR/history.csv written by `nmmkit run examples/kirsch/deck.lua --out OUT_DIR`
(the profile columns sxx_t0_r*, syy_t0_r*, sxx_t90_r*, syy_t90_r*), plots σθθ(r) and
σrr(r) on the lines θ = 0° and θ = 90° against Kirsch's solution, prints the errors and
writes the figure.
"""
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402

# The deck's constants (examples/kirsch/deck.lua): far field, hole radius.
SX, SY, A = -5e6, -10e6, 1.0


def kirsch(r, theta):
    """(σrr, σθθ) of Kirsch's solution at (r, θ), tension positive, Pa."""
    c2 = math.cos(2 * theta)
    q = (A / r) ** 2
    srr = (SX + SY) / 2 * (1 - q) + (SX - SY) / 2 * (1 - 4 * q + 3 * q * q) * c2
    stt = (SX + SY) / 2 * (1 + q) - (SX - SY) / 2 * (1 + 3 * q * q) * c2
    return srr, stt


def profile(h, prefix):
    """Sorted [(r, value)] of the columns '<prefix>_r<r>'."""
    pat = re.compile(re.escape(prefix) + r"_r([0-9.]+)$")
    pts = sorted((float(m.group(1)), v) for k, v in h.items() if (m := pat.match(k)))
    if not pts:
        sys.exit(f"no '{prefix}_r*' columns in history.csv: run the current examples/kirsch/deck.lua")
    return pts


def main():
    out_dir, figure = plot_common.args(__doc__)
    h = plot_common.read_history(out_dir)

    # On θ = 0° (the x axis) σθθ = σyy and σrr = σxx; on θ = 90° (the y axis) σθθ = σxx
    # and σrr = σyy. The points sit 1 mm off the axis: an angle of 1e-3 rad, negligible.
    lines = [
        ("θ = 0°", 0.0, profile(h, "syy_t0"), profile(h, "sxx_t0"), "tab:blue"),
        ("θ = 90°", math.pi / 2, profile(h, "sxx_t90"), profile(h, "syy_t90"), "tab:red"),
    ]

    fig, (ax, ax_err) = plot_common.figure_pair()
    rr = [1 + 4 * i / 400 for i in range(401)]
    print(f"{'line':8} {'r (m)':>6} {'σθθ nmmkit (MPa)':>17} {'Kirsch (MPa)':>13} {'error':>8}")
    for label, theta, hoop, radial, colour in lines:
        ax.plot(rr, [kirsch(r, theta)[1] / 1e6 for r in rr], "-", color=colour, lw=1.4,
                label=f"σθθ Kirsch, {label}")
        ax.plot(rr, [kirsch(r, theta)[0] / 1e6 for r in rr], "--", color=colour, lw=1.0,
                label=f"σrr Kirsch, {label}")
        ax.plot([r for r, _ in hoop], [v / 1e6 for _, v in hoop], "o", color=colour, ms=5,
                mfc="white", label=f"σθθ nmmkit, {label}")
        ax.plot([r for r, _ in radial], [v / 1e6 for _, v in radial], "s", color=colour, ms=3.5,
                label=f"σrr nmmkit, {label}")
        err = [100 * (v - kirsch(r, theta)[1]) / abs(kirsch(r, theta)[1]) for r, v in hoop]
        ax_err.plot([r for r, _ in hoop], err, "o-", color=colour, ms=4, lw=1, mfc="white",
                    label=f"σθθ, {label}")
        for (r, v), e in zip(hoop, err):
            print(f"{label:8} {r:6.2f} {v / 1e6:17.3f} {kirsch(r, theta)[1] / 1e6:13.3f} {e:7.2f} %")
        worst = max(range(len(err)), key=lambda i: abs(err[i]))
        print(f"{label}: largest σθθ error {err[worst]:+.2f} % at r = {hoop[worst][0]:.2f} m")

    ax.axhline(SX / 1e6, color="0.6", lw=0.6, ls=":")
    ax.axhline(SY / 1e6, color="0.6", lw=0.6, ls=":")
    plot_common.frame(ax, (1, 5), "distance from the tunnel centre r (m)  [tunnel radius a = 1 m]",
                      "stress (MPa, tension positive)",
                      "Kirsch: stresses along the symmetry lines" + plot_common.dofs_suffix(out_dir))
    ax.legend(fontsize=7.5, ncol=2, loc="lower right")

    ax_err.axhline(0, color="k", lw=0.6)
    ax_err.axvspan(1, 1.6, color="0.9", zorder=0, label="refine zone of the deck (r < 1.6 a)")
    plot_common.frame(ax_err, (1, 5), "r (m)", "(σθθ nmmkit − Kirsch) / |Kirsch| (%)",
                      "hoop stress error")
    ax_err.legend(fontsize=8)

    plot_common.save(fig, figure)


if __name__ == "__main__":
    main()
