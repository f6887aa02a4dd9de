#!/usr/bin/python3
"""Reference values for the statistics and report tests, from SciPy 1.10 and NumPy,
computed independently of our code:

- statistics_test.cpp: every statistic on generated data sets (below);
- report_command_test.cpp: the report on the fixture runs of tests/data/runs;
- authors_report_test.cpp: Tables 1 to 3 as printed, on the logs in the authors' format
  of tests/data/authors (made by tests/data/authors/make_logs.py), by the paper's rules
  (docs/statistics.md): the last 10 epochs, sd with ddof 0, two-sided Mann-Whitney U not
  corrected and its Bonferroni correction, relative improvements on the printed means,
  rounding half away from zero (Python's Decimal, ROUND_HALF_UP, on the shortest repr).

Run with Debian's interpreter (which has python3-scipy):
    /usr/bin/python3 tests/analysis/make_reference.py --update
rewrites the blocks between the REFERENCE markers of the three tests; without --update
the blocks are printed.

The data sets come from a small integer generator that the test reimplements
(a 64-bit linear congruential generator whose top 24 bits make a uniform in
[0, 1) exactly representable as a double), so that both sides see the same
numbers without shipping thousands of values.
"""
import math
import pathlib
import sys

import numpy as np
import scipy
from scipy import stats

assert scipy.__version__.startswith("1.10"), scipy.__version__

MASK = (1 << 64) - 1


def uniforms(seed, n):
    state = (seed * 0x9E3779B97F4A7C15 + 1) & MASK
    out = []
    for _ in range(n):
        state = (state * 6364136223846793005 + 1442695040888963407) & MASK
        out.append((state >> 40) / float(1 << 24))
    return out


def make(kind, seed, n, scale, shift):
    if kind == "normal12":  # Irwin-Hall: sum of 12 uniforms minus 6, nearly normal
        u = uniforms(seed, 12 * n)
        x = [sum(u[12 * i:12 * i + 12]) - 6.0 for i in range(n)]
    elif kind == "exponential":
        x = [-math.log1p(-v) for v in uniforms(seed, n)]
    elif kind == "integer":  # ties: floor(u * scale), then scale is not applied again
        x = [math.floor(v * scale) for v in uniforms(seed, n)]
        return np.array([v + shift for v in x], dtype=float)
    elif kind == "uniform":
        x = uniforms(seed, n)
    else:
        raise ValueError(kind)
    return np.array([v * scale + shift for v in x], dtype=float)


# name, kind, seed, n, scale, shift
DATASETS = [
    ("norm3", "normal12", 1, 3, 1.0, 0.0),
    ("norm4", "normal12", 2, 4, 1.0, 0.0),
    ("norm5", "normal12", 3, 5, 2.0, 1.0),
    ("norm6", "normal12", 4, 6, 1.0, 0.0),
    ("norm7", "normal12", 5, 7, 1.0, 10.0),
    ("norm11", "normal12", 6, 11, 1.0, 0.0),
    ("norm12", "normal12", 7, 12, 3.0, -2.0),
    ("norm20", "normal12", 8, 20, 1.0, 0.0),
    ("norm50", "normal12", 9, 50, 1.0, 0.0),
    ("norm300a", "normal12", 10, 300, 1.0, 0.0),
    ("norm300b", "normal12", 11, 300, 1.2, 0.15),
    ("norm300c", "normal12", 12, 300, 0.8, 0.3),
    ("norm1000", "normal12", 13, 1000, 5.0, 100.0),
    ("norm3000", "normal12", 14, 3000, 1.0, 0.0),
    ("norm5000", "normal12", 15, 5000, 1.0, 0.0),
    ("exp9", "exponential", 16, 9, 1.0, 0.0),
    ("exp40", "exponential", 17, 40, 1.0, 0.0),
    ("exp300", "exponential", 18, 300, 2.0, 0.0),
    ("exp2000", "exponential", 19, 2000, 1.0, 0.0),
    ("unif100", "uniform", 20, 100, 1.0, 0.0),
    ("int30", "integer", 21, 30, 6.0, 0.0),
    ("int40", "integer", 22, 40, 6.0, 1.0),
    ("int50", "integer", 23, 50, 7.0, 0.0),
    ("int300a", "integer", 24, 300, 20.0, 0.0),
    ("int300b", "integer", 25, 300, 20.0, 2.0),
    ("int5", "integer", 26, 5, 3.0, 0.0),
    ("small5", "normal12", 27, 5, 1.0, 0.0),
    ("small7", "normal12", 28, 7, 1.0, 0.8),
    ("small8", "normal12", 29, 8, 1.0, 0.0),
    ("large30", "normal12", 30, 30, 1.0, 0.5),
    ("large9a", "normal12", 31, 9, 1.0, 0.0),
    ("large9b", "normal12", 32, 9, 1.0, 1.0),
]
DATA = {d[0]: make(d[1], d[2], d[3], d[4], d[5]) for d in DATASETS}

SHAPIRO = ["norm3", "norm4", "norm5", "norm6", "norm7", "norm11", "norm12", "norm20", "norm50",
           "norm300a", "norm1000", "norm3000", "norm5000", "exp9", "exp40", "exp300", "exp2000",
           "unif100", "int30", "int300a"]
GROUP_SETS = [
    ["norm300a", "norm300b", "norm300c"],
    ["int30", "int40", "int50"],
    ["small5", "small7", "small8", "norm6"],
    ["exp40", "norm50"],
    ["int300a", "int300b", "exp300", "norm300a"],
]
MWU_PAIRS = [
    ("small5", "small7"),   # exact: both small, no ties
    ("small8", "large30"),  # exact: one sample of 8, no ties
    ("large9a", "large9b"), # asymptotic: both above 8
    ("int5", "int30"),      # asymptotic because of ties
    ("int300a", "int300b"), # large, many ties
    ("norm300a", "norm300c"),
    ("exp300", "norm300a"),
    ("norm3000", "norm5000"),
    ("exp2000", "norm3000"),
]
# q, k, df
STUDENTIZED = [(3.5, 3, 10.0), (1.0, 2, 5.0), (4.2, 4, 20.0), (2.0, 3, 297.0), (5.0, 5, 1196.0),
               (3.0, 6, 50.0), (0.5, 3, 30.0), (6.0, 3, 15.0), (3.3, 4, 200000.0)]


def royston_float64(x):
    """Royston's W and p-value written out in NumPy in double precision, for n >= 12.

    SciPy 1.10's swilk works in single precision (W good to ~1e-6, p to ~1e-4 at
    n = 300 and ~2e-2 at n = 5000); this transcription of the same formulas
    (Royston 1992, 1995) is the reference at 1e-6 for the larger samples.
    """
    x = np.sort(np.asarray(x, float) - np.median(x))
    n = len(x)
    assert n >= 12
    m = stats.norm.ppf((np.arange(1, n + 1) - 0.375) / (n + 0.25))
    mm = np.sum(m ** 2)
    u = 1 / math.sqrt(n)
    pol = lambda c, v: sum(ci * v ** i for i, ci in enumerate(c))
    an = pol([0, 0.221157, -0.147981, -2.071190, 4.434685, -2.706056], u) + m[-1] / math.sqrt(mm)
    an1 = pol([0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633], u) + m[-2] / math.sqrt(mm)
    phi = (mm - 2 * m[-1] ** 2 - 2 * m[-2] ** 2) / (1 - 2 * an ** 2 - 2 * an1 ** 2)
    a = m / math.sqrt(phi)
    a[-1], a[-2], a[0], a[1] = an, an1, -an, -an1
    w = np.dot(a, x) ** 2 / np.sum((x - x.mean()) ** 2)
    ln = math.log(n)
    mu = pol([-1.5861, -0.31082, -0.083751, 0.0038915], ln)
    sigma = math.exp(pol([-0.4803, -0.082676, 0.0030302], ln))
    return w, stats.norm.sf((math.log(1 - w) - mu) / sigma)


def cxx(v):
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if math.isnan(v):
        return "kNaN"
    return repr(float(v))


def names(ns):
    return "{" + ", ".join(f'"{n}"' for n in ns) + "}"


def block():
    out = ["// Generated by tests/analysis/make_reference.py with SciPy " + scipy.__version__ +
           " and NumPy " + np.__version__ + "; do not edit by hand."]
    out.append("const DatasetSpec kDatasets[] = {")
    for name, kind, seed, n, scale, shift in DATASETS:
        out.append(f'    {{"{name}", Kind::k{kind[0].upper() + kind[1:]}, {seed}, {n}, {cxx(scale)}, {cxx(shift)}}},')
    out.append("};")

    out.append("// name, mean, standard error, median, first value (checks the generator)")
    out.append("const DescriptiveRef kDescriptive[] = {")
    for name, *_ in DATASETS:
        x = DATA[name]
        out.append(f'    {{"{name}", {cxx(np.mean(x))}, {cxx(stats.sem(x)) if len(x) > 1 else "kNaN"}, '
                   f'{cxx(np.median(x))}, {cxx(x[0])}}},')
    out.append("};")

    out.append("// name, SciPy W, SciPy p, float64 W, float64 p (NaN below n = 12)")
    out.append("const ShapiroRef kShapiro[] = {")
    for name in SHAPIRO:
        r = stats.shapiro(DATA[name])
        w64, p64 = royston_float64(DATA[name]) if len(DATA[name]) >= 12 else (math.nan, math.nan)
        assert math.isnan(w64) or abs(w64 - r.statistic) < 5e-6
        out.append(f'    {{"{name}", {cxx(r.statistic)}, {cxx(r.pvalue)}, {cxx(w64)}, {cxx(p64)}}},')
    out.append("};")

    out.append("// groups, Levene (median) W p, ANOVA F p, Kruskal-Wallis H p")
    out.append("const OmnibusRef kOmnibus[] = {")
    for gs in GROUP_SETS:
        g = [DATA[n] for n in gs]
        lv = stats.levene(*g, center="median")
        an = stats.f_oneway(*g)
        kw = stats.kruskal(*g)
        out.append(f"    {{{names(gs)}, {cxx(lv.statistic)}, {cxx(lv.pvalue)}, {cxx(an.statistic)}, "
                   f"{cxx(an.pvalue)}, {cxx(kw.statistic)}, {cxx(kw.pvalue)}}},")
    out.append("};")

    out.append("// group set index, i, j, mean difference, statistic, p")
    out.append("const TukeyRef kTukey[] = {")
    for gi, gs in enumerate(GROUP_SETS):
        g = [DATA[n] for n in gs]
        res = stats.tukey_hsd(*g)
        k = len(g)
        nobs = sum(len(x) for x in g)
        mse = sum((len(x) - 1) * np.var(x, ddof=1) for x in g) / (nobs - k)
        for i in range(k):
            for j in range(i + 1, k):
                se = math.sqrt(mse / 2 * (1 / len(g[i]) + 1 / len(g[j])))
                out.append(f"    {{{gi}, {i}, {j}, {cxx(res.statistic[i, j])}, "
                           f"{cxx(abs(res.statistic[i, j]) / se)}, {cxx(res.pvalue[i, j])}}},")
    out.append("};")

    out.append("// x, y, exact chosen by method='auto', U1, p (two-sided, auto), p asymptotic")
    out.append("const MannWhitneyRef kMannWhitney[] = {")
    for a, b in MWU_PAIRS:
        x, y = DATA[a], DATA[b]
        r = stats.mannwhitneyu(x, y, alternative="two-sided", method="auto")
        ra = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic")
        exact = (len(x) <= 8 or len(y) <= 8) and len(np.unique(np.concatenate([x, y]))) == len(x) + len(y)
        out.append(f'    {{"{a}", "{b}", {cxx(exact)}, {cxx(r.statistic)}, {cxx(r.pvalue)}, {cxx(ra.pvalue)}}},')
    out.append("};")

    out.append("// a, b, Cohen's d with the pooled standard deviation (NumPy)")
    out.append("const PairRef kCohen[] = {")
    for a, b in MWU_PAIRS:
        x, y = DATA[a], DATA[b]
        nx, ny = len(x), len(y)
        sp = math.sqrt(((nx - 1) * np.var(x, ddof=1) + (ny - 1) * np.var(y, ddof=1)) / (nx + ny - 2))
        out.append(f'    {{"{a}", "{b}", {cxx((np.mean(x) - np.mean(y)) / sp)}}},')
    out.append("};")

    out.append("// q, k, df, P(Q > q)")
    out.append("const StudentizedRef kStudentized[] = {")
    for q, k, df in STUDENTIZED:
        out.append(f"    {{{cxx(q)}, {k}, {cxx(df)}, {cxx(stats.studentized_range.sf(q, k, df))}}},")
    out.append("};")

    out.append("// rankdata of int30 (many ties)")
    out.append("const double kRanksInt30[] = {" + ", ".join(cxx(v) for v in stats.rankdata(DATA["int30"])) + "};")
    return "\n".join(out) + "\n"


# ---- the report on run logs ---------------------------------------------------------------

TESTS = pathlib.Path(__file__).resolve().parents[1]
COLUMN = {"FS": "first_success", "TO": "timeout", "AE": "angle_error", "AR": "reward",
          "PS": "success_rate"}
ALIASES = {"collsion": "collision", "outtime": "timeout"}
TABLE2_ORDER = ["PS", "AR", "AE", "TO", "FS"]


def read_log(run):
    import csv
    f = run / "epochs.csv" if (run / "epochs.csv").exists() else run / "epoch_stats.csv"
    rows = list(csv.DictReader(open(f)))
    return {ALIASES.get(k, k): [float(r[k]) for r in rows] for k in rows[0]}


def fmean(values):
    return math.fsum(values) / len(values)


def per_run(log, metric):
    """The paper's per-run metric: PS, AR, AE over the last 10 epochs; FS, TO final."""
    col = log[COLUMN[metric]]
    return fmean(col[-10:]) if metric in ("AR", "PS", "AE") else col[-1]


def sem0(values):
    """Standard error with the population standard deviation: sd(ddof 0) / sqrt(n)."""
    return float(np.std(np.array(values), ddof=0) / math.sqrt(len(values))) if len(values) > 1 else math.nan


def pooled(logs, metric):
    return np.concatenate([np.array(l[COLUMN[metric]][-10:]) for l in logs])


def digits(metric, transfer):
    """(scale, decimals) of Table 1, or Table 3 (FS in steps)."""
    return {"FS": (1, 0) if transfer else (1e3, 1), "TO": (1, 0), "AE": (1, 3), "AR": (1e4, 2),
            "PS": (1, 3)}[metric]


def half_away(value, decimals, grouped=True):
    from decimal import Decimal, ROUND_HALF_UP
    d = Decimal(repr(float(value))).quantize(Decimal(1).scaleb(-decimals), rounding=ROUND_HALF_UP)
    text = f"{d:,.{decimals}f}" if grouped else f"{d:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(d) == 0 else text


def printed_mean(mean, metric, transfer):
    scale, dec = digits(metric, transfer)
    return float(half_away(mean / scale, dec).replace(",", "")) * scale


def p_text(p):
    from decimal import Decimal, ROUND_HALF_UP
    d = Decimal(repr(float(p)))
    e = d.adjusted()
    m = (d.scaleb(-e)).quantize(Decimal("0.01"), rounding=ROUND_HALF_UP)
    if m >= 10:
        m, e = m / 10, e + 1
    return f"{m:.2f} × 10^{e}"


def cohen(a, b):
    na, nb = len(a), len(b)
    sp = math.sqrt(((na - 1) * np.var(a, ddof=1) + (nb - 1) * np.var(b, ddof=1)) / (na + nb - 2))
    return (a.mean() - b.mean()) / sp


def comparisons(logs, pairs, transfer):
    """(a, b, metric, relative on printed means, exact, p, p Bonferroni, d), paper order."""
    out = []
    for a, b in pairs:
        for m in TABLE2_ORDER:
            ma = fmean([per_run(l, m) for l in logs[a]])
            mb = fmean([per_run(l, m) for l in logs[b]])
            ra, rb = printed_mean(ma, m, transfer), printed_mean(mb, m, transfer)
            x, y = pooled(logs[a], m), pooled(logs[b], m)
            p = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic").pvalue
            out.append((a, b, m, (ra - rb) / abs(rb), (ma - mb) / abs(mb), float(p),
                        min(1.0, float(p) * len(pairs)), cohen(x, y)))
    return out


def report_block():
    runs = TESTS / "data" / "runs"
    groups = {"TQC": sorted(runs.glob("tqc-*")), "DRFW-TQC": sorted(runs.glob("drfw-*")),
              "one": sorted(runs.glob("single-*"))}
    logs = {g: [read_log(r) for r in rs] for g, rs in groups.items()}
    out = ["// Generated by tests/analysis/make_reference.py; do not edit by hand.",
           "// group, metric, mean, standard error sd(ddof 0) / sqrt(n) over runs (NaN for one run)",
           "const Table1Ref kTable1[] = {"]
    for g, ls in logs.items():
        for m in COLUMN:
            v = [per_run(l, m) for l in ls]
            out.append(f'    {{"{g}", "{m}", {cxx(fmean(v))}, {cxx(sem0(v))}}},')
    out.append("};")
    out.append("// metric, relative improvement (printed means, exact), p, p Bonferroni x1, Cohen's d")
    out.append("const Table2Ref kTable2[] = {")
    for a, b, m, ri, rx, p, pb, d in comparisons(logs, [("DRFW-TQC", "TQC")], False):
        out.append(f'    {{"{m}", {cxx(ri)}, {cxx(rx)}, {cxx(p)}, {cxx(pb)}, {cxx(d)}}},')
    out.append("};")
    return "\n".join(out) + "\n"


AUTHORS = TESTS / "data" / "authors"
TABLE1_METHODS = ["TQC", "TQC+DL2", "TQC+GFWN", "DRFW-TQC", "SAC", "DDPG"]


def cell_row(name, logs, transfer):
    cells = [name]
    for m in COLUMN:
        v = [per_run(l, m) for l in logs]
        scale, dec = digits(m, transfer)
        mean = half_away(fmean(v) / scale, dec)
        with_error = not transfer or m in ("AR", "PS")
        cells.append(f"{mean} ± {half_away(sem0(v) / scale, dec)}" if with_error else mean)
    return "| " + " | ".join(cells) + " |"


def relative_text(ri):
    t = half_away(100 * ri, 1, grouped=False)
    return ("" if t.startswith("-") or t == "0.0" else "+") + t + "%"


def authors_block():
    logs = {m: [read_log(r) for r in sorted((AUTHORS / "table1" / m).iterdir())] for m in TABLE1_METHODS}
    out = ["// Generated by tests/analysis/make_reference.py; do not edit by hand.",
           "// Table 1 of tests/data/authors/table1, as Markdown rows"]
    out.append("const char* const kTable1Rows[] = {")
    for m in TABLE1_METHODS:
        out.append(f'    "{cell_row(m, logs[m], False)}",')
    out.append("};")
    out.append("// group, metric, mean, standard error (ddof 0), exact")
    out.append("const Table1Ref kTable1[] = {")
    for g in TABLE1_METHODS:
        for m in COLUMN:
            v = [per_run(l, m) for l in logs[g]]
            out.append(f'    {{"{g}", "{m}", {cxx(fmean(v))}, {cxx(sem0(v))}}},')
    out.append("};")
    rows = comparisons(logs, [("DRFW-TQC", "TQC"), ("DRFW-TQC", "SAC"), ("DRFW-TQC", "DDPG")], False)
    out.append("// Table 2, DRFW-TQC against TQC, SAC and DDPG (Bonferroni x3), as Markdown rows")
    out.append("const char* const kTable2Rows[] = {")
    for a, b, m, ri, rx, p, pb, d in rows:
        out.append(f'    "| {a} vs {b} | {m} | {relative_text(ri)} | {p_text(p)} | {p_text(pb)} | '
                   f'{half_away(d, 2)} |",')
    out.append("};")
    out.append("// the same rows exact: versus, metric, relative (printed means), exact, p, p x3, d")
    out.append("const Table2Ref kTable2[] = {")
    for a, b, m, ri, rx, p, pb, d in rows:
        out.append(f'    {{"{b}", "{m}", {cxx(ri)}, {cxx(rx)}, {cxx(p)}, {cxx(pb)}, {cxx(d)}}},')
    out.append("};")
    transfer = {c: [read_log(r) for r in sorted((AUTHORS / "transfer" / c).iterdir())]
                for c in ("with", "without")}
    out.append("// Table 3 of tests/data/authors/transfer, as Markdown rows (FS in steps)")
    out.append("const char* const kTable3Rows[] = {")
    for c, ls in transfer.items():
        out.append(f'    "{cell_row(c, ls, True)}",')
    out.append("};")
    out.append("// Table 3's comparison, with against without: relative improvement of AR and PS")
    (a, b, m, ri_ps, *_), (_, _, _, ri_ar, *_) = comparisons(transfer, [("with", "without")], True)[:2]
    out.append(f"constexpr double kTransferRelativePs = {cxx(ri_ps)};")
    out.append(f"constexpr double kTransferRelativeAr = {cxx(ri_ar)};")
    out.append("// fragaria summary of table1/TQC: seed, AR, PS, AE, FS, TO as printed (1, 3, 4, 0, 0 decimals)")
    out.append("const SummaryRef kSummary[] = {")
    for k, log in enumerate(logs["TQC"], 1):
        v = [half_away(per_run(log, m), d, grouped=False) for m, d in
             (("AR", 1), ("PS", 3), ("AE", 4), ("FS", 0), ("TO", 0))]
        out.append(f'    {{"seed_{k}", ' + ", ".join(f'"{x}"' for x in v) + "},")
    out.append("};")
    return "\n".join(out) + "\n"


def main():
    blocks = {"statistics_test.cpp": block(), "report_command_test.cpp": report_block(),
              "authors_report_test.cpp": authors_block()}
    if "--update" not in sys.argv:
        for name, text in blocks.items():
            sys.stdout.write(f"// ---- {name}\n{text}")
        return
    begin, end = "// BEGIN REFERENCE\n", "// END REFERENCE\n"
    for name, text in blocks.items():
        test = pathlib.Path(__file__).with_name(name)
        src = test.read_text()
        i, j = src.index(begin) + len(begin), src.index(end)
        test.write_text(src[:i] + text + src[j:])


if __name__ == "__main__":
    main()
