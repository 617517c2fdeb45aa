#!/usr/bin/env python3
"""Take-off speed and angle per rate point of a result store, both records (the seed's criterion
and the last contact): n, mean speed, median alpha, and the slope b of the mean speed against u*
by the two end points (Table 3's mean = a + b u*). Used for docs/physics.md, "Take-off speed and
angle against Table 3".  Usage: scripts/launch-table.py STORE [CASE_ID_SUBSTRING]"""
import glob
import json
import statistics
import sys


def slope(points):
    """Least-squares slope of speed on u* over individual take-offs."""
    if len(points) < 2:
        return float("nan")
    mu = statistics.fmean(u for u, _ in points)
    mv = statistics.fmean(v for _, v in points)
    suu = sum((u - mu) ** 2 for u, _ in points)
    return sum((u - mu) * (v - mv) for u, v in points) / suu if suu > 0 else float("nan")


def main():
    store = sys.argv[1]
    only = sys.argv[2] if len(sys.argv) > 2 else ""
    for path in sorted(glob.glob(store + "/cases/*.json")):
        case = json.load(open(path))["case"]
        if only not in case["id"] or not case.get("rates"):
            continue
        rows = []
        pts_c, pts_l = [], []  # (u*, speed) of every take-off, for the least-squares slope
        for r in case["rates"]:
            t = r["takeoffs"]
            lc = t.get("last_contact", {})
            if not t["speed_m_s"]:
                continue
            pts_c += [(r["u_star_m_s"], v) for v in t["speed_m_s"]]
            pts_l += [(r["u_star_m_s"], v) for v in lc.get("speed_m_s", [])]
            rows.append((r["u_star_m_s"], len(t["speed_m_s"]), statistics.fmean(t["speed_m_s"]),
                         statistics.fmean(lc["speed_m_s"]) if lc.get("speed_m_s") else float("nan"),
                         statistics.median(t["alpha_deg"]),
                         statistics.median(lc["alpha_deg"]) if lc.get("alpha_deg") else float("nan")))
        print(f"{case['id']}: u*t = {case['threshold']['u_star_t_m_s']:.4f} m/s")
        print("  u* (m/s) | n | mean speed criterion / last contact (m/s) | median alpha criterion / last contact (deg)")
        for u, n, vc, vl, ac, al in rows:
            print(f"  {u:.4f} | {n} | {vc:.3f} / {vl:.3f} | {ac:.1f} / {al:.1f}")
        if len(rows) >= 2:
            (u0, _, c0, l0, _, _), (u1, _, c1, l1, _, _) = rows[0], rows[-1]
            print(f"  slope b by end points: criterion {(c1 - c0) / (u1 - u0):.3f}, last contact {(l1 - l0) / (u1 - u0):.3f}")
            print(f"  slope b, least squares over every take-off: criterion {slope(pts_c):.3f}, last contact {slope(pts_l):.3f}")


if __name__ == "__main__":
    main()
