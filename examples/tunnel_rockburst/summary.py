"""The burst summary of a tunnel rockburst run, in words, from its summary.json.

    /usr/bin/python3 examples/tunnel_rockburst/summary.py OUT_DIR

scripts/run.sh prints it at the end of its default run.
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    c, fr = s["counts"], s.get("fragments", {})
    ej = fr.get("ejected", {})
    lines = [f"{s['title']}",
             f"  model: {c['particles']} particles in the near field, {c['elements']} elements, {c['dofs']} dofs; "
             f"{s['timings_s']['total']:.0f} s",
             f"  broken links: {c['broken_links_tension']} in tension, {c['broken_links_shear']} in shear "
             f"({c.get('crack_length_m', 0):.1f} m of crack, {c.get('damaged_area_m2', 0):.2f} m² of damaged rock)"]
    depth = fr.get("failure_depth_m")
    if depth:
        n = len(depth["sectors"])
        parts = [f"{360 * i / n:.0f}-{360 * (i + 1) / n:.0f}° {d:.2f}" for i, d in enumerate(depth["sectors"])]
        lines.append("  failure depth from the tunnel wall (m) by sector, counter-clockwise from the right sidewall (0°): " + ", ".join(parts))
    lines.append(f"  fragments separated from the rock mass: {fr.get('count', 0)}, {fr.get('mass_kg', 0):.1f} kg")
    into = " into the tunnel" if fr.get("failure_depth_m") else ""
    lines.append(f"  ejected (faster than {fr.get('ejection_speed_m_s', 0):g} m/s{into}): {ej.get('count', 0)} fragments, "
                 f"{ej.get('mass_kg', 0):.1f} kg, fastest {ej.get('max_speed_m_s', 0):.2f} m/s, mean "
                 f"{ej.get('mean_speed_m_s', 0):.2f} m/s, kinetic energy {ej.get('kinetic_energy_j', 0):.4g} J")
    dyn = [st for st in s.get("stages", []) if st.get("kind") == "dynamic" and "energy_budget" in st]
    if dyn:
        e = dyn[-1]["energy_budget"]
        lines.append(f"  energy of the dynamic stage (J): work of the boundaries {e['external_work']:.4g}, radiated "
                     f"out {e['radiated']:.4g}, kinetic at the end {e['kinetic']:.4g}, closing error "
                     f"{e['closing_error']:.3g}")
    lines.append(f"  outputs in {out}: history.csv, fragments.csv, summary.json, vtk/tunnel_rockburst.pvd "
                 f"(open it in ParaView)")
    figure = os.path.join(out, "figure.png")
    if os.path.exists(figure):
        lines.append(f"  figure: {figure}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
