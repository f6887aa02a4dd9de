#!/usr/bin/python3
"""Writes logs in the paper authors' format (epoch_stats.csv, one folder per seed) for the
report, summary and plot tests (run once; the output is committed). Made up here, in their
format and with their quirks, not copied from their release:

- their column names and misspellings: epoch, success_count, reset_count, success_rate,
  reward, collsion, outtime, first_success, angle_error; epoch is the step count at the end
  of the epoch (1,980 steps per epoch);
- success_rate above 1 in some rows (an episode that ends after the epoch boundary counted
  as a success in the next epoch: 33/32 = 1.03125, 40/39);
- collsion, outtime and angle_error cumulative (angle_error the running mean of all picks);
  first_success 0 until the first success, then that step; DDPG writes it as a float;
- values that make printed rounding matter: TQC's final outtime averages 278.5 (prints 279),
  DRFW-TQC's AR averages exactly 268,650 (26.865 x 10^4, prints 26.87; printf gives 26.86);
  Table 3's FS averages 44 and 21,992 steps.

table1/<method>/seed_<k>/      the six methods of Table 1, 4 seeds, 30 epochs
gfwn/K<k>/seed_<k>/            the GFWN group study of Figure 9 (K = 16 never succeeds)
transfer/<condition>/seed_<k>/ Table 3, with and without the transfer strategy
damaged/<case>/                one damaged copy of table1/DRFW-TQC/seed_1 per damage case
formats/<case>/                the same seed as other tools write CSV (a byte-order mark,
                               quoted cells, CRLF without the last line end): read as it
"""
import pathlib
import shutil

import numpy as np

HERE = pathlib.Path(__file__).parent
HEADER = "epoch,success_count,reset_count,success_rate,reward,collsion,outtime,first_success,angle_error"
STEPS = 1980
EPOCHS = 30
SEEDS = 4


def logistic(e, rise_epoch, width):
    return 1.0 / (1.0 + np.exp(-(e - rise_epoch) / width))


def run(seed, final_ps, final_ar, final_ae, rise_epoch, first_epoch, outtime_per_epoch,
        start_ar=-60000.0, over_one=(), float_first=False, fs_step=None, last_rewards=None):
    """One seed's rows. `over_one`: epochs whose success_count exceeds reset_count by one.
    `fs_step`: the first success's step (else drawn in `first_epoch`); no epoch before the
    one holding it has a success. `last_rewards`: the rewards of the last 10 epochs, as
    given."""
    if fs_step is not None:
        first_epoch = max(first_epoch, (fs_step - 1) // STEPS + 1)
    rng = np.random.default_rng(seed)
    rows = []
    collision = outtime = 0
    first = 0
    angle_sum, picks = 0.0, 0
    for e in range(1, EPOCHS + 1):
        level = logistic(e, rise_epoch, 3.0)
        resets = int(rng.integers(25, 41))
        p = float(np.clip(final_ps * level + rng.normal(0, 0.04), 0, 1))
        succ = int(rng.binomial(resets, p)) if e >= first_epoch else 0
        if e in over_one:
            resets, succ = (32, 33) if e % 2 else (39, 40)
        if succ and not first:
            first = fs_step if fs_step is not None else STEPS * (e - 1) + int(rng.integers(1, STEPS))
        collision += int(rng.integers(5, 40))
        outtime += outtime_per_epoch(e, rng)
        reward = round(float(start_ar + (final_ar - start_ar) * level + rng.normal(0, 9000)), 2)
        if last_rewards is not None and e > EPOCHS - 10:
            reward = last_rewards[e - (EPOCHS - 9)]
        for _ in range(max(succ, 1) * 4):
            angle_sum += abs(rng.normal(final_ae + 0.2 * (1 - level), 0.03))
            picks += 1
        ae = angle_sum / picks
        rows.append([STEPS * e, succ, resets, succ / resets, reward, collision, outtime,
                     float(first) if float_first else first, ae])
    return rows


def write(path, rows, header=HEADER):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(repr(v) if isinstance(v, float) else str(v) for v in r) + "\n")


def to_final(rows, final):
    """Shifts the cumulative outtime so that the last row ends at `final`."""
    shift = final - rows[-1][6]
    for r in rows:
        r[6] = max(0, r[6] + shift)
    for i in range(1, len(rows)):  # stays cumulative
        rows[i][6] = max(rows[i][6], rows[i - 1][6])
    rows[-1][6] = final
    return rows


def steady(mean):
    return lambda e, rng: int(rng.poisson(mean))


# Integer rewards for DRFW-TQC's last 10 epochs: each seed's ten sum to a multiple of 10 and
# the four seeds' means to 4 x 268,650, so AR's mean is exactly 268,650.
def drfw_last_rewards(rng):
    seeds = []
    means = [268650 - 4210, 268650 + 1730, 268650 + 3390, 268650 - 910]
    assert sum(means) == 4 * 268650
    for m in means:
        r = [int(m + rng.integers(-20000, 20000)) for _ in range(9)]
        r.append(10 * m - sum(r))
        seeds.append([float(v) for v in r])
    return seeds


def main():
    for sub in ("table1", "gfwn", "transfer", "damaged", "formats"):
        shutil.rmtree(HERE / sub, ignore_errors=True)
    drfw_rewards = drfw_last_rewards(np.random.default_rng(7))
    tqc_outtime = [278, 279, 278, 279]  # mean 278.5
    methods = [
        # name, PS, AR, AE, rise epoch, first-success epoch, outtime/epoch, over-one epochs
        ("TQC", 0.73, 208700.0, 0.192, 12, 8, 9.5, (24,)),
        ("TQC+DL2", 0.81, 242500.0, 0.175, 10, 5, 8.5, ()),
        ("TQC+GFWN", 0.85, 226900.0, 0.179, 11, 8, 9.0, (23, 27, 29)),
        ("DRFW-TQC", 0.85, 268650.0, 0.153, 9, 4, 8.0, (22, 26)),
        ("SAC", 0.83, 95200.0, 0.171, 13, 10, 10.0, ()),
        ("DDPG", 0.07, -165400.0, 0.447, 15, 12, 14.0, ()),
    ]
    for m, (name, ps, ar, ae, rise, first, out, over) in enumerate(methods):
        for k in range(1, SEEDS + 1):
            rows = run(1000 * m + k, ps, ar, ae, rise + (k % 3) - 1, first + (k % 2), steady(out),
                       over_one=over, float_first=name == "DDPG",
                       last_rewards=drfw_rewards[k - 1] if name == "DRFW-TQC" else None)
            if name == "TQC":
                rows = to_final(rows, tqc_outtime[k - 1])
            write(HERE / "table1" / name / f"seed_{k}" / "epoch_stats.csv", rows)

    for g, (ps, rise) in {2: (0.74, 13), 4: (0.85, 10), 8: (0.69, 14), 16: (0.0, 30)}.items():
        for k in range(1, SEEDS + 1):
            rows = run(5000 + 100 * g + k, ps, 226900.0 if ps else -190000.0, 0.18, rise, 6 if ps else 99,
                       steady(9.0))
            write(HERE / "gfwn" / f"K{g}" / f"seed_{k}" / "epoch_stats.csv", rows)

    with_fs = [40, 44, 48, 44]            # mean 44
    without_fs = [21000, 22984, 21992, 21992]  # mean 21,992
    for k in range(1, SEEDS + 1):
        rows = run(7000 + k, 0.89, 622100.0, 0.091, 4, 1, steady(3.7), start_ar=200000.0,
                   fs_step=with_fs[k - 1])
        write(HERE / "transfer" / "with" / f"seed_{k}" / "epoch_stats.csv", rows)
        rows = run(7100 + k, 0.77, 410400.0, 0.188, 14, 1, steady(9.3),
                   fs_step=without_fs[k - 1])
        write(HERE / "transfer" / "without" / f"seed_{k}" / "epoch_stats.csv", rows)

    # Damage cases, each from table1/DRFW-TQC/seed_1 (line 1 the header, line n+1 epoch n).
    source = (HERE / "table1" / "DRFW-TQC" / "seed_1" / "epoch_stats.csv").read_text().splitlines()

    def damaged(case, lines, end="\n", sep="\n", folder="damaged"):
        path = HERE / folder / case / "epoch_stats.csv"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes((sep.join(lines) + end).encode("utf-8"))

    def cell(line, column, value):
        cells = line.split(",")
        cells[column] = value
        return ",".join(cells)

    damaged("missing-row", source[:15] + source[16:])                  # epoch 15 left out
    damaged("duplicated-row", source[:13] + [source[12]] + source[13:])  # epoch 12 twice
    damaged("blank-line", source[:21] + [""] + source[21:])            # blank line 22
    damaged("duplicated-column", [source[0] + ",reward"] +
            [line + "," + line.split(",")[4] for line in source[1:]])
    damaged("header-change", source[:18] + [HEADER.replace("collsion", "collision")
                                            .replace("outtime", "timeout")] + source[18:])
    damaged("no-line-end", source[:-1] + [source[-1][:12]], end="")    # the last row cut
    damaged("bad-cells", source[:4] + [cell(source[4], 3, "-0.02")] + source[5:9] +
            [cell(source[9], 4, "nan")] + source[10:14] + [cell(source[14], 8, "0.2x")] +
            source[15:20] + [cell(source[20], 3, "1.6")] + source[21:])
    damaged("many-bad", [source[0]] + [cell(line, 4, "") for line in source[1:]])
    # Other separators and line ends: one problem each, not one per column or cell.
    damaged("semicolons", [line.replace(",", ";") for line in source])
    damaged("tabs", [line.replace(",", "\t") for line in source])
    damaged("cr-line-ends", source, end="\r", sep="\r")
    # A quote opened in line 11's reward, closed in line 12's epoch: one record, refused once.
    damaged("quote-across-lines", source[:10] + [cell(source[10], 4, '"' + source[10].split(",")[4]),
                                                 cell(source[11], 0, source[11].split(",")[0] + '"')]
            + source[12:])
    # One wrong value or row: named alone, not the rows after it.
    damaged("epoch-off", source[:11] + [cell(source[11], 0, "21779")] + source[12:])
    damaged("short-row", source[:13] + [source[13].rsplit(",", 1)[0]] + source[14:])
    # The cumulative columns: collsion and outtime never fall; first_success keeps its step,
    # which is not after its row's epoch.
    damaged("collsion-falls", source[:14] + [cell(source[14], 5, "33")] + source[15:])
    damaged("outtime-falls", source[:24] + [cell(source[24], 6, "18")] + source[25:])
    damaged("first-success-changes", source[:19] + [cell(source[19], 7, "9368")] + source[20:])
    damaged("first-success-late", source[:4] + [cell(source[4], 7, "9386")] + source[5:])

    # The same rows as other tools write CSV, each read as the source is.
    def quoted(line, extra):
        return ",".join('"' + c + '"' for c in line.split(",") + [extra])
    damaged("byte-order-mark", ["\ufeff" + source[0]] + source[1:], folder="formats")
    damaged("quoted", [quoted(source[0], "note")] +
            [quoted(line, 'ok, ""as run""') for line in source[1:]], folder="formats")
    damaged("crlf-no-line-end", source, end="", sep="\r\n", folder="formats")


if __name__ == "__main__":
    main()
