#!/usr/bin/python3
"""Prints the pairs of bench/adaptive_compare.sh side by side: for each pair found in the
output folder (<name>_0 drawn, <name>_1 adaptive), the wall time (the run's and its
dynamic stages') and its ratio, the particles stepped at the end, the elements converted,
broken links, the first broken link's time (decks with a `broken` history), the peak wall
force (decks with an F_top history), the failure depth (the largest over the sectors)
and the fragments' and ejecta's mass, each with the adaptive run's difference from the
drawn."""
import csv
import json
import sys
from pathlib import Path


def measures(run: Path):
    s = json.loads((run / "summary.json").read_text())
    c, f = s["counts"], s["fragments"]
    m = {
        "wall s": s["timings_s"]["total"],
        "dynamic stages s": sum(st["timings_s"]["total"] for st in s["stages"] if st.get("kind") == "dynamic"),
        "particles": c["particles"],
        "converted": s["adaptive"]["converted_elements"],
        "broken links": c["broken_links_tension"] + c["broken_links_shear"],
        "fragments kg": f.get("mass_kg", 0.0),
        "ejected kg": f.get("ejected", {}).get("mass_kg", 0.0),
    }
    depth = f.get("failure_depth_m")
    if depth:
        m["failure depth m"] = depth["max"]
        for i, d in enumerate(depth["sectors"]):
            m[f"depth sector {i + 1} m"] = d
    rows = list(csv.DictReader(open(run / "history.csv")))
    if rows and "broken" in rows[0]:
        first = next((r for r in rows if float(r["broken"]) > 0), None)
        if first:
            m["first broken link at s"] = float(first["time"])
    if rows and "F_top" in rows[0]:
        peak = max(rows, key=lambda r: abs(float(r["F_top"])))
        m["peak F_top N/m"] = abs(float(peak["F_top"]))
        m["peak at s"] = float(peak["time"])
    return m


def main(out: str) -> None:
    folder = Path(out)
    names = sorted({p.name[:-2] for p in folder.glob("*_0") if (p / "summary.json").exists()})
    for name in names:
        drawn, adaptive = folder / f"{name}_0", folder / f"{name}_1"
        if not (adaptive / "summary.json").exists():
            print(f"{name}: the adaptive run did not finish\n")
            continue
        a, b = measures(drawn), measures(adaptive)
        print(f"### {name}\n")
        print("| measure | drawn | adaptive | adaptive / drawn − 1 |")
        print("|---|---|---|---|")
        for key in a:
            x, y = a[key], b.get(key, float("nan"))
            rel = f"{y / x - 1:+.1%}" if x else "–"
            print(f"| {key} | {x:.4g} | {y:.4g} | {rel} |")
        print(f"\nwall-time ratio adaptive / drawn: {b['wall s'] / a['wall s']:.2f} "
              f"(dynamic stages {b['dynamic stages s'] / a['dynamic stages s']:.2f})\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/adaptive")
