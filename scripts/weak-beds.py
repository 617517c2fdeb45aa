#!/usr/bin/env python3
"""Bonded beds that let go far below their siblings (docs/physics.md, "How bonded beds fail").

Usage: scripts/weak-beds.py STORE_DIR [RATIO]      (e.g. data/table2; RATIO default 0.6)

A bonded bed's threshold is the u* that lifts its first grain, so it is set by the bed's weakest
surface grain. For every bonded (material, d, F_phi) of the store this lists the bed records
whose u*t is below RATIO times the median of the point's beds, with the first bond the wind
broke in the lowest entraining probe (mode, azimuth from downstream, angle from the vertical,
the upper grain's exposure above H_bed in d), then the same bond statistics for the weak and
the other records, and what the weak beds' rate runs measured (steady or not, take-offs).
Reads the case files only; writes nothing.
"""
import collections
import glob
import json
import os
import statistics
import sys


def lowest_entraining_bond(threshold):
    probes = [p for p in threshold.get("probes", []) if p.get("entrained") and p.get("first_broken_bond")]
    return min(probes, key=lambda p: p["u_star_m_s"])["first_broken_bond"] if probes else None


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    ratio = float(sys.argv[2]) if len(sys.argv) == 3 else 0.6
    points = collections.defaultdict(list)
    for f in sorted(glob.glob(os.path.join(sys.argv[1], "cases", "*.json"))):
        c = json.load(open(f))["case"]
        t = c.get("threshold", {})
        if c["cohesion_G"] == 0 or not t.get("found"):
            continue
        key = (c["material"], round(c["diameter_m"] * 1e6), c["cohesion_G"])
        points[key].append((c["bed_key"], t["u_star_t_m_s"], t["t_crit_s"], lowest_entraining_bond(t), c["rates"]))
    stats = {True: collections.defaultdict(list), False: collections.defaultdict(list)}
    records = weak = 0
    print("material d_um F_G bed u*t/median u*t t_crit_s first-bond(mode azimuth vertical exposure_d) rates(steady, count)")
    for key in sorted(points):
        median = statistics.median(r[1] for r in points[key])
        for bed, ut, t_crit, bond, rates in points[key]:
            records += 1
            is_weak = ut / median < ratio
            if bond:
                s = stats[is_weak]
                s["azimuth"].append(abs(bond["from_downstream_deg"]))
                s["vertical"].append(bond["from_vertical_deg"])
                s["exposure"].append(bond["exposure_d"])
            if not is_weak:
                continue
            weak += 1
            b = (f'{bond["mode"]} {bond["from_downstream_deg"]:.0f} {bond["from_vertical_deg"]:.0f} {bond["exposure_d"]:.2f}'
                 if bond else "none")
            r = " ".join(f'({"steady" if q["steady"] else "not steady"}, {q["count_in_window"]})' for q in rates)
            print(f"{key[0]} {key[1]} {key[2]:g} {bed} {ut / median:.2f} {ut:.3f} {t_crit:.3f} {b} {r}")
    print(f"{weak} of {records} bonded bed records below {ratio} x their point's median")
    for is_weak, label in ((True, "weak"), (False, "others")):
        s = stats[is_weak]
        if s["azimuth"]:
            print(f"{label}: first bond |azimuth| median {statistics.median(s['azimuth']):.0f} deg, from vertical "
                  f"{statistics.median(s['vertical']):.0f} deg, exposure {statistics.median(s['exposure']):.2f} d "
                  f"({len(s['azimuth'])} records)")


if __name__ == "__main__":
    main()
