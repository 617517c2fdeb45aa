#!/usr/bin/env python3
"""Two result stores of the same cases side by side: equal accuracy, bed for bed (docs/accuracy.md).

Usage: scripts/compare-stores.py OLD_STORE NEW_STORE [--tol 0.05] [--csv FILE]

For every case id in both stores (the same beds and run seeds when the campaigns share their
seed): the threshold (each a bracket midpoint; "same" when the brackets are identical, "within"
when the midpoints differ by at most the bracket tolerance --tol, relative), and at each rate
point the rate, the mean take-off speed, the mean of ln alpha and the std of beta, each judged
within its 95% interval: |new - old| <= 1.96 sqrt(se_old^2 + se_new^2), with the standard errors
of independent samples (Poisson sigma for the rate; sd / sqrt(n) for the means; sd / sqrt(2 n)
for the std). Both runs share the run seed, so identical physics gives identical numbers; the
independent-sample interval is the tolerance a difference has to stay inside. Rate points are
run at multiples of each bed's own threshold: where the thresholds differ, so do their u*; such
points are compared at the same multiple (the campaign's design point) and counted apart. Prints one line per case and point, then the totals
and the CPU seconds and particle-steps per phase; --csv writes every rate point (new / old with
its combined relative sigma) for a figure.
"""
import argparse
import glob
import json
import math
import os


def load(store):
    out = {}
    for f in glob.glob(os.path.join(store, "cases", "*.json")):
        c = json.load(open(f))["case"]
        out[c["id"]] = c
    return out


def moments(xs):
    n = len(xs)
    if n < 2:
        return n, float("nan"), float("nan")
    m = sum(xs) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return n, m, sd


def within(a, sa, b, sb):
    if any(map(math.isnan, (a, sa, b, sb))):
        return None
    return abs(b - a) <= 1.96 * math.hypot(sa, sb)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--tol", type=float, default=0.05, help="the bracket tolerance (relative), default 0.05")
    ap.add_argument("--csv", help="write the rate points to this CSV file")
    a = ap.parse_args()
    rows = []
    old, new = load(a.old), load(a.new)
    ids = sorted(set(old) & set(new))
    if not ids:
        raise SystemExit("compare-stores: no case id in both stores")
    tally = {"threshold": [0, 0], "rate": [0, 0], "speed": [0, 0], "alpha": [0, 0], "beta": [0, 0]}
    cost = {k: [0.0, 0.0] for k in ("threshold_cpu_s", "rates_cpu_s", "cpu_s", "threshold_particle_steps",
                                     "rates_particle_steps", "particle_steps")}
    for i in ids:
        o, n = old[i], new[i]
        to, tn = o["threshold"], n["threshold"]
        same = (to["bracket_lo_m_s"], to["bracket_hi_m_s"]) == (tn["bracket_lo_m_s"], tn["bracket_hi_m_s"])
        rel = tn["u_star_t_m_s"] / to["u_star_t_m_s"] - 1.0
        ok = same or abs(rel) <= a.tol
        tally["threshold"][0] += ok
        tally["threshold"][1] += 1
        print(f"{i}: u*t {to['u_star_t_m_s']:.4f} -> {tn['u_star_t_m_s']:.4f} ({100 * rel:+.1f}%, "
              f"{'same bracket' if same else 'within tolerance' if ok else 'OUTSIDE'})")
        for k in cost:
            cost[k][0] += o["cost"].get(k, 0.0)
            cost[k][1] += n["cost"].get(k, 0.0)
        if len(o["rates"]) != len(n["rates"]):
            print(f"  rate points differ in number ({len(o['rates'])} / {len(n['rates'])}): not compared")
            continue
        for ro, rn in zip(o["rates"], n["rates"]):
            moved = abs(rn["u_star_m_s"] / ro["u_star_m_s"] - 1.0) > 1e-9
            if ro["rate_per_m2_s"] > 0 and rn["rate_per_m2_s"] > 0:
                ratio = rn["rate_per_m2_s"] / ro["rate_per_m2_s"]
                rel = math.hypot(ro["rate_sigma_per_m2_s"] / ro["rate_per_m2_s"], rn["rate_sigma_per_m2_s"] / rn["rate_per_m2_s"])
                rows.append((i, o["material"], o["diameter_m"] * 1e6, o["cohesion_G"], ro["u_star_m_s"] / to["u_star_t_m_s"],
                             ro["u_star_m_s"], rn["u_star_m_s"], ro["rate_per_m2_s"], rn["rate_per_m2_s"], ratio, ratio * rel))
            tally["moved"] = tally.get("moved", 0) + moved
            verdicts = []
            r = within(ro["rate_per_m2_s"], ro["rate_sigma_per_m2_s"], rn["rate_per_m2_s"], rn["rate_sigma_per_m2_s"])
            verdicts.append(("rate", r, f"{ro['rate_per_m2_s']:.3g} -> {rn['rate_per_m2_s']:.3g}"))
            so, sn = moments(ro["takeoffs"]["speed_m_s"]), moments(rn["takeoffs"]["speed_m_s"])
            verdicts.append(("speed", within(so[1], so[2] / math.sqrt(max(so[0], 1)), sn[1], sn[2] / math.sqrt(max(sn[0], 1))),
                             f"{so[1]:.3f} -> {sn[1]:.3f} m/s"))
            ao = moments([math.log(x) for x in ro["takeoffs"]["alpha_deg"] if x > 0])
            an = moments([math.log(x) for x in rn["takeoffs"]["alpha_deg"] if x > 0])
            verdicts.append(("alpha", within(ao[1], ao[2] / math.sqrt(max(ao[0], 1)), an[1], an[2] / math.sqrt(max(an[0], 1))),
                             f"median {math.exp(ao[1]) if ao[0] > 1 else float('nan'):.1f} -> "
                             f"{math.exp(an[1]) if an[0] > 1 else float('nan'):.1f} deg"))
            bo, bn = moments(ro["takeoffs"]["beta_deg"]), moments(rn["takeoffs"]["beta_deg"])
            verdicts.append(("beta", within(bo[2], bo[2] / math.sqrt(2 * max(bo[0], 1)), bn[2], bn[2] / math.sqrt(2 * max(bn[0], 1))),
                             f"std {bo[2]:.2f} -> {bn[2]:.2f} deg"))
            line = []
            for name, v, txt in verdicts:
                if v is None:
                    line.append(f"{name} n/a")
                    continue
                tally[name][0] += v
                tally[name][1] += 1
                line.append(f"{name} {txt}{'' if v else ' OUTSIDE'}")
            at = f"u* {ro['u_star_m_s']:.4g}" + (f" -> {rn['u_star_m_s']:.4g}" if moved else "")
            print(f"  {at}: take-offs {so[0]} -> {sn[0]}; " + "; ".join(line))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("case,material,diameter_um,cohesion_G,u_star_over_threshold,u_star_old_m_s,u_star_new_m_s,"
                    "rate_old,rate_new,new_over_old,new_over_old_sigma\n")
            for r in rows:
                f.write(",".join(str(x) if isinstance(x, str) else f"{x:.6g}" for x in r) + "\n")
    moved = tally.pop("moved", 0)
    print("within:", ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in tally.items()),
          f"(rate points at a moved u*, their bed's threshold having moved: {moved})")
    print("cost old -> new (ratio):", ", ".join(
        f"{k} {v[0]:.4g} -> {v[1]:.4g} ({v[1] / v[0]:.2f})" for k, v in cost.items() if v[0] > 0))


if __name__ == "__main__":
    main()
