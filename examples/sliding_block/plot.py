#!/usr/bin/python3
"""Sliding block on a frictional wall: nmmkit against s(t) = ½ g (sin θ − cos θ tan φ) t².

Usage: /usr/bin/python3 examples/sliding_block/plot.py OUT_DIR FIGURE.png [THETA PHI]

Reads OUT_DIR/history.csv written by `nmmkit run examples/sliding_block/deck.lua --out
OUT_DIR` (ux of the block centre, the wall forces), prints s(1 s) against the closed form
and writes the figure: displacement along the slope and the wall's force on the block.
THETA and PHI (degrees) default to the deck's 30 and 20.
"""
import csv
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plot_common  # noqa: E402,F401  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402

G = 9.81


def main():
    if len(sys.argv) not in (3, 5):
        sys.exit(__doc__)
    out_dir, figure = sys.argv[1], sys.argv[2]
    theta, phi = (float(sys.argv[3]), float(sys.argv[4])) if len(sys.argv) == 5 else (30.0, 20.0)
    with open(os.path.join(out_dir, "history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time"]) for r in rows]
    ux = [float(r["ux"]) for r in rows]
    fx = [float(r["Fx"]) for r in rows]
    fy = [float(r["Fy"]) for r in rows]
    a = G * (math.sin(math.radians(theta)) - math.cos(math.radians(theta)) * math.tan(math.radians(phi)))
    a = max(a, 0.0)
    exact = [0.5 * a * ti * ti for ti in t]
    if exact[-1] > 0:
        print(f"s({t[-1]:g} s) = {ux[-1]:.5f} m, closed form {exact[-1]:.5f} m, "
              f"ratio {ux[-1] / exact[-1]:.4f}")
    else:
        print(f"s({t[-1]:g} s) = {ux[-1]:.3e} m (phi >= theta: the block sticks)")

    fig, (ax, axf) = plt.subplots(1, 2, figsize=(10, 4))
    ax.plot(t, ux, label="nmmkit (block centre)")
    ax.plot(t, exact, "k--", label=r"$\frac{1}{2} g (\sin\theta - \cos\theta \tan\phi)\, t^2$")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement along the slope (m)")
    ax.set_title(f"θ = {theta:g}°, φ = {phi:g}°")
    ax.legend()
    axf.plot(t, fx, label="wall force x (along the slope)")
    axf.plot(t, fy, label="wall force y (normal)")
    axf.set_xlabel("time (s)")
    axf.set_ylabel("force on the block (N per m thickness)")
    axf.legend()
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    print(f"wrote {figure}")


if __name__ == "__main__":
    main()
