#!/usr/bin/env python3
"""Writes a JSON file without its clock and machine fields, keys sorted, so that two runs of the
same work compare byte for byte: strip-clock.py IN OUT. Used by check-identical.sh and
check-distributed.sh."""
import json
import re
import sys

CLOCK = re.compile(r"^(date|created|host|hostname|wall_s|cpu_s|.*_wall_s|.*_cpu_s|seconds|elapsed_s|rate_per_s|steps_per_s)$")


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if not CLOCK.match(k)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        data = json.load(f)
    with open(sys.argv[2], "w") as f:
        json.dump(strip(data), f, sort_keys=True, indent=1)
