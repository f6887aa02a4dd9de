#!/usr/bin/env python3
"""Writes the small run directories the plot tests read (deterministic).

tqc/seed_{1,2,3}, sac/seed_{1,2,3}: epochs.csv (10 epochs), episodes.csv (60
episodes), contacts.csv (40 contacts) in the formats of docs/run-directory.md.
known/: numbers the tests assert exactly (see test_cmd_plot.cpp).
empty_run/: header-only files (a run that has logged nothing yet).
"""
import math
import os
import random

EPOCHS = "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,angle_error"
EPISODES = ("episode,seed,start_step,steps,return,picks,targets,success,terminated,truncated,"
            "ee_x,ee_y,ee_z,target_x,target_y,target_z,grasp_correct,angle_error")
CONTACTS = "step,episode,fruit,target,picked,angle_error,link"


def write(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(header + "\n")
        for row in rows:
            f.write(",".join(str(v) for v in row) + "\n")


def run(folder, seed, skill):
    rng = random.Random(seed)
    epochs = []
    for e in range(1, 11):
        resets = 20
        rate = min(1.0, max(0.0, skill * (1 - math.exp(-e / 4)) + rng.uniform(-0.05, 0.05)))
        successes = round(rate * resets)
        epochs.append([e * 4000, successes, resets, round(successes / resets, 4),
                       round(-20000 + 30000 * rate + rng.uniform(-500, 500), 1), 3 * e, e, 2500, 0.04])
    write(f"{folder}/epochs.csv", EPOCHS, epochs)
    episodes = []
    for i in range(60):
        target = (0.6 + rng.uniform(-0.05, 0.05), rng.uniform(-0.25, 0.25), 0.3 + rng.uniform(-0.05, 0.05))
        correct = rng.random() < skill
        spread = 0.02 if correct else 0.12
        ee = [round(t + rng.gauss(0, spread), 4) for t in target]
        episodes.append([i, 1000 + i, i * 200, 200, -100.0, 4 if correct else 1, 4, int(correct),
                         int(correct), int(not correct), *ee, *(round(t, 4) for t in target), int(correct), 0.03])
    write(f"{folder}/episodes.csv", EPISODES, episodes)
    contacts = []
    for i in range(40):
        is_target = rng.random() < 0.75
        contacts.append([i * 50, i // 2, rng.randrange(6), int(is_target), int(is_target),
                         round(rng.uniform(0.0, 0.07), 4), "finger"])
    write(f"{folder}/contacts.csv", CONTACTS, contacts)


for k in (1, 2, 3):
    run(f"tqc/seed_{k}", 10 + k, 0.85)
    run(f"sac/seed_{k}", 20 + k, 0.5)

# known/: two epochs; three contacts, target below, target at the threshold, non-target below.
write("known/epochs.csv", EPOCHS, [[4000, 1, 4, 0.25, 100.0, 0, 0, 0, 0.1],
                                   [8000, 3, 4, 0.75, 300.0, 0, 0, 0, 0.1]])
write("known/contacts.csv", CONTACTS, [[10, 0, 0, 1, 1, 0.01, "finger"],
                                       [20, 0, 1, 1, 0, 0.05, "finger"],
                                       [30, 0, 2, 0, 1, 0.02, "hand"]])
write("known/episodes.csv", EPISODES, [[0, 1, 0, 100, -10, 1, 4, 0, 1, 0, 0.6, 0.1, 0.3, 0.6, 0.1, 0.3, 1, 0.01],
                                       [1, 2, 100, 100, -10, 0, 4, 0, 0, 1, 0.7, -0.1, 0.4, 0.62, 0.0, 0.28, 0, 0.2]])
for name, header in (("epochs.csv", EPOCHS), ("episodes.csv", EPISODES), ("contacts.csv", CONTACTS)):
    write(f"empty_run/{name}", header, [])
