#!/usr/bin/python3
"""Which template pivot rule each anchor's maps approach as its motor ramp shrinks.

Usage: ramp_vs_pivot.py RAMP_DIR RULES_DIR
  RAMP_DIR   the anchor.motor_ramp_s sweep of configs/validity.toml (OUT/anchor_motor_ramp_s)
  RULES_DIR  the template under each pivot rule on the same grid:
             selfright run configs/template_rules.toml --out RULES_DIR \
               --set 'engines.run=["template"]' --set 'grid.phase=[0.25, 0.5]' \
               --set 'engines.variants=[]'

Prints, per anchor, attempt and ramp, the cells (of every phase) where the anchor's outcome
(success or not, its default settings) equals the template's under each rule. Standard library
only, so it runs wherever selfright does.
"""
import csv
import sys
from collections import defaultdict


def outcomes(path, engine_filter):
    """{(setting, attempt, wing, leg, phase): success} of the default variant's rows."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if not engine_filter(row["engine"]) or row["variant"] != "default":
                continue
            key = (row["engine"], row["setting"], row["attempt"], row["wing_amplitude_deg"],
                   row["leg_amplitude_deg"], row["phase"])
            out[key] = row["success"] == "true"
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    anchors = outcomes(sys.argv[1] + "/results.csv", lambda e: e != "template")
    rules = outcomes(sys.argv[2] + "/results.csv", lambda e: e == "template")
    # counts[(anchor, attempt, ramp)][rule] = [agree, cells]
    counts = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for (engine, setting, attempt, w, l, p), ok in anchors.items():
        ramp = setting.split("=", 1)[1]
        for (_, rule_setting, r_attempt, rw, rl, rp), t_ok in rules.items():
            if (r_attempt, rw, rl, rp) != (attempt, w, l, p):
                continue
            c = counts[(engine, attempt, ramp)][rule_setting.split("=", 1)[1]]
            c[0] += ok == t_ok
            c[1] += 1
    names = sorted({r for v in counts.values() for r in v})
    print("| anchor | attempt | motor ramp (s) | " + " | ".join(names) + " |")
    print("| --- | --- | --- | " + " | ".join("---" for _ in names) + " |")
    for (engine, attempt, ramp) in sorted(counts, key=lambda k: (k[0], k[1], float(k[2]))):
        c = counts[(engine, attempt, ramp)]
        print(f"| {engine} | {attempt} | {ramp} | " +
              " | ".join(f"{c[n][0]} of {c[n][1]}" for n in names) + " |")


if __name__ == "__main__":
    main()
