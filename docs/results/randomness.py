#!/usr/bin/env python3
"""docs/results.md, "Repeated attempts with randomness": the table and figure of a run of
configs/randomness.toml. P(righted within 5 attempts) against the noise on each wing cycle's
period, at the good (0.0) and the bad (0.3) starting phase and over all ten starting phases, for
each engine, with the independence prediction beside it.

    selfright run configs/randomness.toml --out results/randomness
    /usr/bin/python3 docs/results/randomness.py results/randomness   # table on stdout, PNG
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

folder = sys.argv[1] if len(sys.argv) > 1 else "results/randomness"
p = pd.read_csv(f"{folder}/probabilities.csv")
p["sd"] = p["setting"].str.split("=").str[1].astype(float)
n = p["attempt_k"].max()
last = p[p["attempt_k"] == n]
colours = {"template": "#1f77b4", "bullet": "#d62728", "mujoco": "#2ca02c"}

print(f"| noise sd (s) | start phase | " + " | ".join(
    f"{e} P [95 %] (independent)" for e in colours) + " |")
print("| --- | --- |" + " --- |" * len(colours))
for sd in sorted(last["sd"].unique()):
    for phase, name in ((0.0, "0.0 (good)"), (0.3, "0.3 (bad)")):
        cells = []
        for e in colours:
            r = last[(last["sd"] == sd) & (last["phase"] == phase) & (last["engine"] == e)].iloc[0]
            cells.append(f"{r.P_righted:.2f} [{r.P_lo:.2f}, {r.P_hi:.2f}] ({r.P_independent:.2f})")
        print(f"| {sd:g} | {name} | " + " | ".join(cells) + " |")
    cells = []
    for e in colours:
        r = last[(last["sd"] == sd) & (last["engine"] == e)]
        cells.append(f"{r.P_righted.mean():.2f} ({r.P_independent.mean():.2f})")
    print(f"| {sd:g} | mean of 10 | " + " | ".join(cells) + " |")

fig, axes = plt.subplots(1, 3, figsize=(7, 2.6), sharey=True)
for ax, (title, sel) in zip(axes, (("start phase 0.0 (good)", last["phase"] == 0.0),
                                   ("start phase 0.3 (bad)", last["phase"] == 0.3),
                                   ("mean over 10 start phases", last["phase"] >= 0))):
    for e, c in colours.items():
        d = last[sel & (last["engine"] == e)].groupby("sd")
        m = d[["P_righted", "P_lo", "P_hi", "P_independent"]].mean().reset_index()
        ax.plot(m["sd"], m["P_righted"], "o-", color=c, label=e, ms=3)
        if title.startswith("start"):
            ax.fill_between(m["sd"], m["P_lo"], m["P_hi"], color=c, alpha=0.12)
        ax.plot(m["sd"], m["P_independent"], ":", color=c, lw=1)
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("wing period noise sd (s)", fontsize=8)
    ax.tick_params(labelsize=7)
axes[0].set_ylabel(f"P(righted within {n} attempts)", fontsize=8)
axes[0].legend(fontsize=7, loc="lower right")
fig.text(0.5, 0.005, "dotted: the independence prediction from the single-attempt phase map; "
         "bands: 95 % Wilson intervals", ha="center", fontsize=6.5)
fig.tight_layout(rect=(0, 0.05, 1, 1))
fig.savefig("docs/results/randomness.png", dpi=150)
