#!/usr/bin/env python3
"""The threshold-definition study's tables and figure (docs/nearbed-flow.md, "Threshold definitions").

For each store <DIR>/<option>-<box>-w<window> it runs `entrain-calibrate thresholds` (the first
take-off threshold, the rate ln 2 / (A T) that definition reads, and the u* at which the case's
rate runs reach it: calibrate/fit/rate_threshold, so no formula is copied here) and reads the
rate runs of the stores that made them from their case files. Writes <DIR>/thresholds.csv,
<DIR>/rates.csv and <DIR>/threshold-definitions.png (gnuplot), and prints the Markdown tables.
Usage: scripts/threshold-definition-table.py [DIR] [CALIBRATE]
(defaults data/studies/threshold-definition, build/release/calibrate/entrain-calibrate)"""
import csv, glob, io, json, os, re, subprocess, sys

d = sys.argv[1] if len(sys.argv) > 1 else "data/studies/threshold-definition"
cal = sys.argv[2] if len(sys.argv) > 2 else "build/release/calibrate/entrain-calibrate"
name = re.compile(r"(?P<option>.+)-(?P<box>\d+x\d+)-w(?P<window>[0-9.]+)$")
thresholds, rates = [], []
for store in sorted(glob.glob(os.path.join(d, "*-w*"))):
    m = name.match(os.path.basename(store))
    if not m or not glob.glob(os.path.join(store, "cases", "*.json")):
        continue
    out = subprocess.run([cal, "thresholds", "--out", store], check=True, capture_output=True, text=True).stdout
    for r in csv.DictReader(io.StringIO(out)):
        thresholds.append(dict(option=m["option"], box=m["box"], window_s=float(r["window_s"]),
                               box_area_m2=float(r["box_area_m2"]), first_takeoff_u_star_m_s=float(r["first_takeoff_u_star_m_s"]),
                               first_takeoff_rate_per_m2_s=float(r["first_takeoff_rate_per_m2_s"])))
    overrides = json.load(open(os.path.join(store, "campaign.json")))["accuracy"].get("overrides", {})
    if overrides.get("rate_duration_s", 1.0) < 0.01:
        continue  # a threshold-only store: its rate run is a token one
    for f in glob.glob(os.path.join(store, "cases", "*.json")):
        case = json.load(open(f))["case"]
        for q in case.get("rates", []):
            rates.append(dict(option=m["option"], box=m["box"], u_star_m_s=q["u_star_m_s"], t_first_s=q["t_first_s"],
                              window_s=q["window_end_s"] - q["window_start_s"], count_in_window=q["count_in_window"],
                              rate_per_m2_s=q["rate_per_m2_s"], rate_sigma_per_m2_s=q["rate_sigma_per_m2_s"]))

def write(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

thresholds.sort(key=lambda r: (r["option"], r["box"], r["window_s"]))
rates.sort(key=lambda r: (r["option"], r["box"], r["u_star_m_s"]))
write(os.path.join(d, "thresholds.csv"), thresholds)
write(os.path.join(d, "rates.csv"), rates)

print("| option | box (d) | window (s) | A T (m^2 s) | rate it reads, ln 2 / (A T) (per m^2 s) | first take-off u*t (m/s) |")
print("|---|---|---|---|---|---|")
for r in thresholds:
    print(f"| {r['option']} | {r['box'].replace('x', ' x ')} | {r['window_s']:g} | {r['box_area_m2'] * r['window_s']:.2e} | "
          f"{r['first_takeoff_rate_per_m2_s']:.3g} | {r['first_takeoff_u_star_m_s']:.4f} |")
print()
print("| option | box (d) | u* (m/s) | first take-off (s) | steady window (s) | take-offs in it | rate (per m^2 s) |")
print("|---|---|---|---|---|---|---|")
for r in rates:
    tf = f"{r['t_first_s']:.3f}" if r["t_first_s"] >= 0 else "none"
    rate = f"{r['rate_per_m2_s']:.3g} +- {r['rate_sigma_per_m2_s']:.2g}" if r["count_in_window"] else f"0 (< {r['rate_sigma_per_m2_s']:.2g})"
    print(f"| {r['option']} | {r['box'].replace('x', ' x ')} | {r['u_star_m_s']:.2f} | {tf} | {r['window_s']:.3f} | "
          f"{r['count_in_window']} | {rate} |")

plot = f"""set terminal pngcairo size 1100,450
set output '{os.path.join(d, "threshold-definitions.png")}'
set datafile separator ','
set multiplot layout 1,2
set title 'First take-off threshold against the rate it reads'
set logscale x
set xlabel 'ln 2 / (A T) (per m^2 s)'
set ylabel 'u*t (m/s)'
set key top left
plot for [o in 'seed cj-gusts'] for [b in '40x20 80x40'] '{os.path.join(d, "thresholds.csv")}' \\
  using (strcol(1) eq o && strcol(2) eq b ? $6 : 1/0):5 with linespoints title o.' '.b
set title 'Rate in the steady window (0: drawn at 1e4)'
set logscale y
unset logscale x
set xlabel 'u* (m/s)'
set ylabel 'N_e (per m^2 s)'
plot for [o in 'seed cj-gusts'] for [b in '40x20 80x40'] '{os.path.join(d, "rates.csv")}' \\
  using (strcol(1) eq o && strcol(2) eq b ? $3 : 1/0):($7 > 0 ? $7 : 1e4) with linespoints title o.' '.b
unset multiplot
"""
subprocess.run(["gnuplot"], input=plot, text=True, check=True)
