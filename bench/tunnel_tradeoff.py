"""The tunnel rockburst's speed/accuracy trade (bench/tunnel_tradeoff.sh runs the sweep):
for every run of the sweep, its cost (wall time, peak memory, dofs, particles) and its
error against the finest run of the sweep, as a markdown table and a Pareto plot.

    /usr/bin/python3 bench/tunnel_tradeoff.py SWEEP_DIR [FIGURE.png]

SWEEP_DIR holds one folder per run (its nmmkit output) and runs.txt, one line per run:
"<name> <peak RSS kB> <the -D parameters>"; the first line is the reference (the finest).

Errors, each against the reference run:
- hoop: the wall hoop stress histories (crown, both sidewalls; the deck's disc means
  hoop_*_disc where both runs have them, else its point probes) before the reference's
  first broken link, the largest difference over that window relative to the largest
  |value| there (the run's history interpolated to the reference's times);
- broken links, crack length (the broken links' summed facet length, which does not
  grow with the link count along a crack of fixed length), damaged area (the particles
  with a broken link), failure depth (the largest
  over the sectors), ejected mass and their kinetic energy at the end: relative
  differences.
"""
import csv
import json
import os
import sys

import numpy as np


def load(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(run_dir, "history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    h = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return s, h


def measures(s):
    c, fr = s["counts"], s.get("fragments", {})
    ej = fr.get("ejected", {})
    return {
        "broken": c["broken_links_tension"] + c["broken_links_shear"],
        "crack": c.get("crack_length_m", 0.0),
        "damaged": c.get("damaged_area_m2", 0.0),
        "depth": fr.get("failure_depth_m", {}).get("max", 0.0),
        "ejected_mass": ej.get("mass_kg", 0.0),
        "ejected_ke": ej.get("kinetic_energy_j", 0.0),
    }


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else (0.0 if a == 0 else float("inf"))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    sweep = sys.argv[1]
    runs = []
    with open(os.path.join(sweep, "runs.txt")) as f:
        for line in f:
            name, rss, *params = line.split()
            runs.append((name, int(rss), " ".join(params)))
    ref_s, ref_h = load(os.path.join(sweep, runs[0][0]))
    ref_m = measures(ref_s)
    broken = ref_h["broken"]
    t_break = ref_h["time"][np.argmax(broken > 0)] if (broken > 0).any() else ref_h["time"][-1]
    window = ref_h["time"] <= t_break
    rows, unfinished = [], []
    for name, rss, params in runs:
        if not os.path.exists(os.path.join(sweep, name, "summary.json")):
            unfinished.append((name, params))
            continue
        s, h = load(os.path.join(sweep, name))
        m = measures(s)
        hoop = 0.0
        # The disc means (the rock 0 to 0.2 m from the wall) where the deck has them: a
        # point probe reads one particle, whose place moves with the particle size.
        keys = ("hoop_right_disc", "hoop_left_disc", "hoop_crown_disc")
        if not all(k in ref_h and k in h for k in keys):
            keys = ("hoop_right", "hoop_left", "hoop_crown")
        for key in keys:
            ref = ref_h[key][window]
            mine = np.interp(ref_h["time"][window], h["time"], h[key])
            hoop = max(hoop, np.max(np.abs(mine - ref)) / np.max(np.abs(ref)))
        err = {k: rel(m[k], ref_m[k]) for k in ref_m}
        rows.append(dict(name=name, params=params, wall=s["timings_s"]["total"], rss=rss / 1024.0,
                         dofs=s["counts"]["dofs"], particles=s["counts"]["particles"], hoop=hoop, **m,
                         **{"e_" + k: v for k, v in err.items()}))
    ref_wall = rows[0]["wall"]
    print(f"reference: {runs[0][0]} ({runs[0][2]}); hoop window: t <= {t_break * 1e3:.3f} ms "
          f"(the reference's first broken link)\n")
    print("| run | -D parameters | wall s | cost / finest | peak MB | dofs | particles | hoop err | broken "
          "(err) | crack length m (err) | damaged area m² (err) | failure depth m (err) | ejected kg (err) | ejected KE J (err) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | `{r['params']}` | {r['wall']:.1f} | {r['wall'] / ref_wall:.3f} | {r['rss']:.0f} | "
              f"{r['dofs']} | {r['particles']} | {100 * r['hoop']:.1f} % | {r['broken']} ({100 * r['e_broken']:.0f} %) | "
              f"{r['crack']:.2f} ({100 * r['e_crack']:.0f} %) | {r['damaged']:.2f} ({100 * r['e_damaged']:.0f} %) | "
              f"{r['depth']:.2f} ({100 * r['e_depth']:.0f} %) | {r['ejected_mass']:.1f} "
              f"({100 * r['e_ejected_mass']:.0f} %) | {r['ejected_ke']:.4g} ({100 * r['e_ejected_ke']:.0f} %) |")
    for name, params in unfinished:
        print(f"| {name} | `{params}` | did not finish (see {name}.log) | | | | | | | | | | | |")
    if len(sys.argv) == 3:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 5.5))
        floor = 0.1  # %: an error of zero is drawn here (log axis)
        for key, label, marker in (("hoop", "wall hoop history before fracture", "o"),
                                   ("e_depth", "failure depth", "D"), ("e_broken", "broken links", "s"), ("e_crack", "crack length", "v"), ("e_damaged", "damaged area", "P"),
                                   ("e_ejected_mass", "ejected mass", "^")):
            xs = [r["wall"] / ref_wall for r in rows[1:]]
            ys = [max(floor, 100 * r[key]) for r in rows[1:]]
            ax.scatter(xs, ys, marker=marker, label=label)
        for r in rows[1:]:
            ax.annotate(r["name"], (r["wall"] / ref_wall, max(floor, 100 * r["hoop"])), fontsize=7, xytext=(3, -9),
                        textcoords="offset points")
        ax.legend(fontsize=8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time / the finest run's")
        ax.set_ylabel("error against the finest run (%)")
        ax.set_title("tunnel rockburst: cost against error (bench/tunnel_tradeoff.sh)")
        ax.grid(True, lw=0.4, alpha=0.6)
        fig.tight_layout()
        fig.savefig(sys.argv[2], dpi=110)
        print(f"\nwrote {sys.argv[2]}")


if __name__ == "__main__":
    main()
