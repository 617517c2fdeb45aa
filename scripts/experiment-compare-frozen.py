#!/usr/bin/env python3
"""Compares two rate runs at the same u* (frozen deep grains vs not): rate, take-off statistics
with standard errors, and cost. Usage: experiment-compare-frozen.py DIR_A DIR_B U_STAR"""
import csv, json, math, sys

def load(d, u):
    res = json.load(open(f"{d}/results.json"))
    rate = next(r for r in res["rate"] if abs(r["u_star_m_s"] - float(u)) < 1e-9)
    ev = list(csv.DictReader(open(f"{d}/events-u{u}.csv")))
    ev = [e for e in ev if rate["window_start_s"] <= float(e["time_s"]) <= rate["window_end_s"]]
    return rate, ev

def mean_se(xs):
    n = len(xs)
    if n < 2:
        return float("nan"), float("nan")
    m = sum(xs) / n
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, s / math.sqrt(n)

a, ea = load(sys.argv[1], sys.argv[3])
b, eb = load(sys.argv[2], sys.argv[3])
print(f"{'':24s} {'A: ' + sys.argv[1]:>34s} {'B: ' + sys.argv[2]:>34s}   |A-B|/sigma")
def row(name, ma, sa, mb, sb):
    z = abs(ma - mb) / math.hypot(sa, sb) if sa > 0 or sb > 0 else float("nan")
    print(f"{name:24s} {ma:16.5g} +- {sa:<14.3g} {mb:16.5g} +- {sb:<14.3g}   {z:.2f}")
row("rate /m^2/s", a["rate_per_m2_s"], a["rate_uncertainty_per_m2_s"],
    b["rate_per_m2_s"], b["rate_uncertainty_per_m2_s"])
for key in ("speed_m_s", "alpha_deg", "beta_deg", "path_length_m"):
    ma, sa = mean_se([float(e[key]) for e in ea])
    mb, sb = mean_se([float(e[key]) for e in eb])
    row("mean " + key, ma, sa, mb, sb)
print(f"{'take-offs in window':24s} {len(ea):16d} {'':17s} {len(eb):16d}")
print(f"{'t_crit s':24s} {a['t_crit_s']:16.5g} {'':17s} {b['t_crit_s']:16.5g}")
print(f"{'particle-steps':24s} {a['particle_steps']:16.4g} {'':17s} {b['particle_steps']:16.4g}"
      f"   A/B = {a['particle_steps'] / b['particle_steps']:.3f}")
print(f"{'wall s':24s} {a['wall_s']:16.4g} {'':17s} {b['wall_s']:16.4g}"
      f"   A/B = {a['wall_s'] / b['wall_s']:.3f}")
