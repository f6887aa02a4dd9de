#!/usr/bin/python3
"""Writes the tiny run directories the report tests read (run once; the output is committed).

tqc-{1,2,3}/epochs.csv          our format, 12 epochs each
drfw-{1,2,3}/epoch_stats.csv    the paper authors' format (collsion, outtime)
single-1/epochs.csv             a group of one run
bad-short/epochs.csv            8 epochs (too few)
bad-column/epochs.csv           no angle_error column
bad-nan/epochs.csv              a NaN reward
bad-text/epoch_stats.csv        a non-numeric success_rate
"""
import pathlib
import numpy as np

HERE = pathlib.Path(__file__).parent
OURS = "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,angle_error"
AUTHORS = "epoch,success_count,reset_count,success_rate,reward,collsion,outtime,first_success,angle_error"


def run(seed, epochs, skill):
    rng = np.random.default_rng(seed)
    rows = []
    collision = timeout = 0
    first = 0
    angle_sum, picks = 0.0, 0
    for e in range(1, epochs + 1):
        resets = int(rng.integers(8, 14))
        p = min(0.95, skill * e / epochs + rng.uniform(0, 0.1))
        succ = int(rng.binomial(resets, p))
        if succ and not first:
            first = int(1980 * (e - 1) + rng.integers(1, 1980))
        collision += int(rng.integers(0, 30))
        timeout += int(rng.integers(0, 4))
        reward = round(float(rng.normal(20000 * skill * e / epochs, 3000)), 2)
        for _ in range(succ * 4):
            angle_sum += abs(rng.normal(0.3 - 0.15 * skill, 0.05))
            picks += 1
        ae = round(angle_sum / picks, 6) if picks else 0.0
        rows.append([1980 * e, succ, resets, round(succ / resets, 6), reward, collision, timeout, first, ae])
    return rows


def write(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")


for i in range(1, 4):
    write(HERE / f"tqc-{i}" / "epochs.csv", OURS, run(100 + i, 12, 0.6))
    write(HERE / f"drfw-{i}" / "epoch_stats.csv", AUTHORS, run(200 + i, 12, 0.9))
write(HERE / "single-1" / "epochs.csv", OURS, run(300, 12, 0.7))
write(HERE / "bad-short" / "epochs.csv", OURS, run(400, 8, 0.5))
write(HERE / "bad-column" / "epochs.csv", OURS.rsplit(",", 1)[0], [r[:-1] for r in run(401, 12, 0.5)])
rows = run(402, 12, 0.5)
rows[4][4] = "nan"
write(HERE / "bad-nan" / "epochs.csv", OURS, rows)
rows = run(403, 12, 0.5)
rows[6][3] = "0.5x"
write(HERE / "bad-text" / "epoch_stats.csv", AUTHORS, rows)
