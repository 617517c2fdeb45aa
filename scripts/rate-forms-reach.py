#!/usr/bin/env python3
"""How close can a rate law come to a campaign's steady rates? (docs/calibration.md)

Usage: scripts/rate-forms-reach.py STORE_DIR      (e.g. data/table2)

For every steady rate point of the store it fits, by weighted least squares on ln(rate) with
weights (rate / sigma)^2 (the Poisson log-likelihood's quadratic approximation), and counts the
points within 3 Poisson sigma:
  - per point: a power of u* fitted at each (material, d, F_phi) alone (the report's ceiling,
    there fitted by Poisson likelihood);
  - global forms, one per material, read with each point's mean DEM threshold (a perfect
    threshold law): Eq. 13 times powers (the scheme's eq13-threshold-power and one more
    exponent), and "jump" forms, N d^2 / sqrt(g/d) = exp(P(ln T, ln d)) (u*/u*t)^Q(ln T, ln d),
    with T = u*t / sqrt(g d) and P, Q polynomials of rising degree; and two-regime forms, one
    power law for the cohesionless points and, for the bonded ones, P and Q polynomials in
    L = ln(T / T0(d)), T0 the cohesionless T at the same diameter (the hold the bond adds).
Exploration only: nothing here is written into a scheme.
"""
import collections
import glob
import json
import math
import sys

G = 9.81


def solve(m, b):
    n = len(b)
    a = [row[:] + [b[i]] for i, row in enumerate(m)]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(a[r][i]))
        a[i], a[p] = a[p], a[i]
        for r in range(n):
            if r != i:
                f = a[r][i] / a[i][i]
                for k in range(i, n + 1):
                    a[r][k] -= f * a[i][k]
    return [a[i][n] / a[i][i] for i in range(n)]


def wls(rows, y, w):
    k = len(rows[0])
    m = [[sum(wi * r[a] * r[b] for r, wi in zip(rows, w)) for b in range(k)] for a in range(k)]
    v = [sum(wi * r[a] * yi for r, wi, yi in zip(rows, w, y)) for a in range(k)]
    return solve(m, v)


def load(store):
    points, thresholds = [], collections.defaultdict(list)
    for f in sorted(glob.glob(store + "/cases/*.json")):
        c = json.load(open(f))["case"]
        key = (c["material"], round(c["diameter_m"] * 1e6), c["cohesion_G"])
        if c["threshold"]["found"]:
            thresholds[key].append(c["threshold"]["u_star_t_m_s"])
        for r in c["rates"]:
            if r["steady"] and r["rate_per_m2_s"] > 0 and r["rate_sigma_per_m2_s"] > 0:
                points.append((key, c["diameter_m"], r["u_star_m_s"], r["rate_per_m2_s"], r["rate_sigma_per_m2_s"]))
    return points, {k: sum(v) / len(v) for k, v in thresholds.items()}


def features(form, d, u, ut, t0=None, cohesionless=False):
    lt, lr, ld = math.log(ut / math.sqrt(G * d)), math.log(u / ut), math.log(d / 1e-3)
    if form.startswith("two regimes"):
        c = 1.0 if cohesionless else 0.0
        b, el = 1.0 - c, lt - math.log(t0)
        cohesionless_part = [c, c * ld, c * lr, c * lr * ld]
        return cohesionless_part + {
            "two regimes, bonded P quadratic and Q linear in L": [b, b * el, b * el * el, b * lr, b * lr * el],
            "two regimes, bonded P and Q quadratic in L, linear in ln d": [b, b * el, b * el * el, b * ld, b * lr,
                                                                           b * lr * el, b * lr * el * el],
            "two regimes, bonded P cubic, Q quadratic in L, both linear in ln d": [
                b, b * el, b * el ** 2, b * el ** 3, b * ld, b * ld * el, b * lr, b * lr * el, b * lr * el ** 2,
                b * lr * ld],
        }[form]
    return {
        "eq13-threshold-power": [1, lt, lr],
        "eq13-threshold-power, m linear in ln T": [1, lt, lr, lr * lt],
        "jump, P and Q linear in ln T": [1, lt, lr, lr * lt],
        "jump, P and Q quadratic in ln T": [1, lt, lt * lt, lr, lr * lt, lr * lt * lt],
        "jump, quadratic in ln T, linear in ln d": [1, lt, lt * lt, ld, lr, lr * lt, lr * lt * lt, lr * ld],
        "jump, quadratic in ln T, bilinear in ln d": [1, lt, lt * lt, ld, ld * lt, lr, lr * lt, lr * lt * lt, lr * ld,
                                                     lr * ld * lt],
        "jump, cubic in ln T, bilinear in ln d": [1, lt, lt ** 2, lt ** 3, ld, ld * lt, lr, lr * lt, lr * lt ** 2,
                                                 lr * lt ** 3, lr * ld, lr * ld * lt],
    }[form]


def offset(form, d, u, ut):
    base = 0.5 * math.log(G / d) - 2 * math.log(d)  # grains per d^2 per sqrt(d / g)
    if form.startswith("eq13"):
        return base + 2 * math.log(u / math.sqrt(G * d)) + math.log(1 - (ut / u) ** 2)
    return base


def within(pred, n, s):
    return sum(1 for p, a, b in zip(pred, n, s) if abs(p - a) <= 3 * b)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    points, ut_mean = load(sys.argv[1])
    by_material = collections.defaultdict(list)
    for p in points:
        by_material[p[0][0]].append(p)
    for material, pts in sorted(by_material.items()):
        groups = collections.defaultdict(list)
        for p in pts:
            groups[p[0]].append(p)
        hits = n_pts = params = 0
        for key, g in groups.items():
            u = [p[2] for p in g]
            if len(set(u)) < 2:
                continue
            n, s = [p[3] for p in g], [p[4] for p in g]
            c = wls([[1, math.log(x)] for x in u], [math.log(x) for x in n], [(a / b) ** 2 for a, b in zip(n, s)])
            hits += within([math.exp(c[0] + c[1] * math.log(x)) for x in u], n, s)
            n_pts += len(g)
            params += 2
        print(f"{material}: a power of u* at each point alone ({params} parameters): {hits} of {n_pts} within 3 sigma")
        t0 = {(k[1]): v / math.sqrt(G * k[1] * 1e-6) for k, v in ut_mean.items() if k[0] == material and k[2] == 0}
        for form in ("eq13-threshold-power", "eq13-threshold-power, m linear in ln T", "jump, P and Q linear in ln T",
                     "jump, P and Q quadratic in ln T", "jump, quadratic in ln T, linear in ln d",
                     "jump, quadratic in ln T, bilinear in ln d", "jump, cubic in ln T, bilinear in ln d",
                     "two regimes, bonded P quadratic and Q linear in L",
                     "two regimes, bonded P and Q quadratic in L, linear in ln d",
                     "two regimes, bonded P cubic, Q quadratic in L, both linear in ln d"):
            if form.startswith("two regimes") and any(p[0][1] not in t0 for p in pts):
                continue  # a diameter without its cohesionless threshold

            def row(p):
                return features(form, p[1], p[2], ut_mean[p[0]], t0.get(p[0][1]), p[0][2] == 0)

            use = [p for p in pts if p[2] > ut_mean[p[0]]]
            y = [math.log(p[3]) - offset(form, p[1], p[2], ut_mean[p[0]]) for p in use]
            c = wls([row(p) for p in use], y, [(p[3] / p[4]) ** 2 for p in use])
            pred = [0.0 if p[2] <= ut_mean[p[0]] else
                    math.exp(sum(a * b for a, b in zip(c, row(p))) + offset(form, p[1], p[2], ut_mean[p[0]]))
                    for p in pts]
            print(f"{material}: {form} ({len(c)} parameters): "
                  f"{within(pred, [p[3] for p in pts], [p[4] for p in pts])} of {len(pts)} within 3 sigma")


if __name__ == "__main__":
    main()
