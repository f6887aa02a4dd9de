#!/usr/bin/python3
"""Expected numbers for report_command_test.cpp, from the fixture run
directories in tests/data/runs, computed with NumPy and SciPy 1.10 following
the protocol of shared/facts/paper-setup.md independently of our code.

    /usr/bin/python3 tests/analysis/make_report_reference.py
prints the C++ tables to paste between the REFERENCE markers of the test.
"""
import csv
import pathlib

import numpy as np
from scipy import stats

RUNS = pathlib.Path(__file__).resolve().parents[1] / "data" / "runs"
COLUMN = {"FS": "first_success", "TO": "timeout", "AE": "angle_error", "AR": "reward",
          "PS": "success_rate"}
ALIASES = {"collsion": "collision", "outtime": "timeout"}


def read(run):
    f = run / "epochs.csv" if (run / "epochs.csv").exists() else run / "epoch_stats.csv"
    rows = list(csv.DictReader(open(f)))
    return {ALIASES.get(k, k): np.array([float(r[k]) for r in rows]) for k in rows[0]}


def per_run(log, metric):
    col = log[COLUMN[metric]]
    return col[-10:].mean() if metric in ("AR", "PS") else col[-1]


groups = {"TQC": sorted(RUNS.glob("tqc-*")), "DRFW-TQC": sorted(RUNS.glob("drfw-*")),
          "one": sorted(RUNS.glob("single-*"))}
logs = {g: [read(r) for r in runs] for g, runs in groups.items()}

print("// group, metric, mean, standard error over runs (NaN for one run)")
print("const Table1Ref kTable1[] = {")
for g, ls in logs.items():
    for m in COLUMN:
        v = np.array([per_run(l, m) for l in ls])
        se = stats.sem(v) if len(v) > 1 else float("nan")
        print(f'    {{"{g}", "{m}", {v.mean()!r}, {"kNaN" if np.isnan(se) else repr(float(se))}}},')
print("};")

print("// metric, parametric path, relative improvement, p, Cohen's d (DRFW-TQC vs TQC)")
print("const Table2Ref kTable2[] = {")
for m in COLUMN:
    a = np.concatenate([l[COLUMN[m]][-10:] for l in logs["DRFW-TQC"]])
    b = np.concatenate([l[COLUMN[m]][-10:] for l in logs["TQC"]])
    normal = stats.shapiro(a).pvalue > 0.05 and stats.shapiro(b).pvalue > 0.05
    parametric = normal and stats.levene(a, b).pvalue > 0.05
    if parametric:
        p = stats.tukey_hsd(a, b).pvalue[0, 1]
    else:
        p = stats.mannwhitneyu(a, b, alternative="two-sided").pvalue  # one comparison: Bonferroni x1
    sp = np.sqrt(((len(a) - 1) * a.var(ddof=1) + (len(b) - 1) * b.var(ddof=1)) / (len(a) + len(b) - 2))
    ri = (a.mean() - b.mean()) / abs(b.mean())
    print(f'    {{"{m}", {str(bool(parametric)).lower()}, {ri!r}, {float(p)!r}, {(a.mean() - b.mean()) / sp!r}}},')
print("};")
