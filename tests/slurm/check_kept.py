#!/usr/bin/env python3
"""Checks that resuming a study kept every outcome recorded before it.

    check_kept.py BEFORE.csv AFTER.csv

Both are `vivfarm export results`, BEFORE taken when a job was cancelled,
AFTER once a resubmitted job completed the study. Every case of BEFORE must
be in AFTER with the same outcome, metrics, solver statistics, wall time and
worker: a case run again after the resume would carry another worker name
and wall time. (on_front, selected and the d_*_pct columns may change: they
depend on the results that came later.) Exit 0 when all hold, 1 otherwise.
"""
import csv
import sys

KEPT = ("status", "failure_kind", "failure_message", "failure_t_s", "attempts", "E_VIV_J",
        "E_drag_J", "P2P1_m", "P2P2_m", "P2P3_m", "steps", "dt_s", "scheme", "wall_s", "worker")


def by_case(path):
    with open(path, newline="") as f:
        return {int(r["case_id"]): r for r in csv.DictReader(f)}


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    before, after = by_case(argv[1]), by_case(argv[2])
    problems = []
    if not before:
        problems.append(f"{argv[1]} holds no outcome: nothing was recorded before the resume")
    for cid, row in sorted(before.items()):
        if cid not in after:
            problems.append(f"case {cid}: recorded before the resume, missing after it")
            continue
        changed = [k for k in KEPT if row[k] != after[cid][k]]
        if changed:
            problems.append(f"case {cid}: changed by the resume in {changed}: "
                            f"{[row[k] for k in changed]} -> {[after[cid][k] for k in changed]}")
    for p in problems:
        print(f"check_kept: FAIL {p}", file=sys.stderr)
    print(f"check_kept: {len(before)} outcomes recorded before the resume, "
          f"{len(before) - len(problems)} kept unchanged of {len(after)} after it")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
