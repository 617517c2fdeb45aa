#!/usr/bin/env python3
"""The near-bed flow study's thresholds against Iversen & White (1982), per option.

For each store <OUT>/screen-<option>-<material> it runs `entrain-calibrate report` when the
report is older than the cases (a threshold study has no scheme; its report's Fig. 2 CSV gives
the bed mean at each diameter beside the published curves of calibrate/fit/published_thresholds,
so no formula is copied here), then prints one Markdown table: option | material | d | u*t |
Iversen & White | ratio, and per option the sand exponent and the largest sand error.
Usage: scripts/nearbed-table.py [OUT_DIR] [CALIBRATE]  (defaults out/nearbed, build/release/...);
STUDY=select tabulates the selection study's stores (select-<option>-<material>) instead."""
import csv, glob, math, os, subprocess, sys

out = sys.argv[1] if len(sys.argv) > 1 else "out/nearbed"
cal = sys.argv[2] if len(sys.argv) > 2 else "build/release/calibrate/entrain-calibrate"
study = os.environ.get("STUDY", "screen")
rows = {}
for store in sorted(glob.glob(os.path.join(out, study + "-*"))):
    cases = glob.glob(os.path.join(store, "cases", "*.json"))
    if not cases:
        continue
    fig2 = os.path.join(store, "report", "fig2_threshold_vs_diameter.csv")
    if not os.path.exists(fig2) or os.path.getmtime(fig2) < max(map(os.path.getmtime, cases)):
        subprocess.run([cal, "report", "--out", store], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if not os.path.exists(fig2):
        continue
    option = os.path.basename(store)[len(study) + 1:].rsplit("-", 1)[0]
    for r in csv.DictReader(open(fig2)):
        if float(r["cohesion_G"]) != 0.0:
            continue
        rows.setdefault(option, []).append((r["material"], float(r["diameter_um"]), float(r["u_star_t_mean_m_s"]),
                                            float(r["iversen_white_1982_m_s"]), int(r["beds"])))

print("| option | material | d (um) | beds | u*t (m/s) | Iversen & White (m/s) | ratio |")
print("|---|---|---|---|---|---|---|")
for option, rs in rows.items():
    for m, d, u, iw, n in sorted(rs):
        print(f"| {option} | {m} | {d:.0f} | {n} | {u:.3f} | {iw:.3f} | {u / iw:.2f} |")
print()
print("| option | sand exponent (first to last d) | sand max error | snow ratios |")
print("|---|---|---|---|")
for option, rs in rows.items():
    sand = sorted((d, u, iw) for m, d, u, iw, _ in rs if m == "sand")
    snow = sorted((d, u, iw) for m, d, u, iw, _ in rs if m == "snow")
    exp = (math.log(sand[-1][1] / sand[0][1]) / math.log(sand[-1][0] / sand[0][0])) if len(sand) > 1 else float("nan")
    err = max((abs(u / iw - 1.0) for _, u, iw in sand), default=float("nan"))
    rng = f"{sand[0][0]:.0f}-{sand[-1][0]:.0f} um" if sand else ""
    print(f"| {option} | {exp:.2f} ({rng}) | {100 * err:.0f}% | " +
          ", ".join(f"{d:.0f} um {u / iw:.2f}" for d, u, iw in snow) + " |")
