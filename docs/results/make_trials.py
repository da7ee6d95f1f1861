#!/usr/bin/env python3
"""Writes examples/trials.csv: a made-up trial log in the [measured] layout (docs/measured.md).

Not a measurement: each attempt succeeds with a stated probability that rises with both
amplitudes, h = clip(0.1 + 0.8 (A_L - 20) / 40 (A_W - 68) / 12, 0.05, 0.95), drawn with a fixed
seed, 5 trials of up to 5 attempts per cell, as the robot of the same group was tested. It shows
the layout a lab's log takes and exercises the comparison (examples/measured.toml).

    /usr/bin/python3 docs/results/make_trials.py > examples/trials.csv
"""
import random

rng = random.Random(7)
print("# Made up by selfright (docs/results/make_trials.py), not measured on a robot: each attempt")
print("# succeeds with h = clip(0.1 + 0.8 (leg - 20) / 40 (wing - 68) / 12, 0.05, 0.95), seed 7.")
print("wing_amplitude_deg,leg_amplitude_deg,trial,attempt,outcome")
for wing in (72, 76, 80):
    for leg in (20, 40, 60):
        h = min(0.95, max(0.05, 0.1 + 0.8 * (leg - 20) / 40 * (wing - 68) / 12))
        for trial in range(1, 6):
            for attempt in range(1, 6):
                ok = rng.random() < h
                print(f"{wing},{leg},{trial},{attempt},{'success' if ok else 'failure'}")
                if ok:
                    break
