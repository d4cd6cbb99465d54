#!/usr/bin/env python3
"""Checks a finished study from its two CSV exports, independently of the farm.

    check_front.py RESULTS.csv PARETO.csv CASES

RESULTS.csv is `vivfarm export results`, PARETO.csv `vivfarm export pareto`,
CASES the study's case count (baseline included). Asserts that every case has
exactly one outcome (done with finite metrics, or failed with a reason), that
the baseline is done, and that the exported front is exactly the set a brute
force non-dominated filter finds over the exported design results (the
non-strict domination of storage/pareto_archive.hpp: a dominates b iff
a <= b everywhere and a != b), with the selected design the front member
nearest the origin once scaled by the baseline (spec/solver.md section 6).
Exit 0 when all hold; 1 with one line per broken rule otherwise.
"""
import csv
import math
import sys

OBJECTIVES = ("|E_drag|", "|E_VIV|", "P2P1", "P2P2", "P2P3")


def objectives(row):
    """J of storage/objectives.cpp, from one exported row."""
    e_viv = float(row["E_VIV_J"])
    e_drag = float(row["E_drag_J"])
    return (abs(e_drag), abs(e_viv), float(row["P2P1_m"]), float(row["P2P2_m"]), float(row["P2P3_m"]))


def dominates(a, b):
    return all(x <= y for x, y in zip(a, b)) and a != b


def brute_force_front(designs):
    return {i for i, j in designs.items() if not any(dominates(k, j) for k in designs.values())}


def closest_to_reference(front, designs, reference):
    scales = [r if math.isfinite(r) and r != 0.0 else 1.0 for r in reference]
    best, best_norm2 = None, 0.0
    for i in sorted(front):
        norm2 = 0.0
        for x, s in zip(designs[i], scales):
            ratio = x / s
            norm2 += ratio * ratio
        if best is None or norm2 < best_norm2:
            best, best_norm2 = i, norm2
    return best


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check(results_path, pareto_path, cases):
    problems = []
    results = read_rows(results_path)
    pareto = read_rows(pareto_path)

    ids = [int(r["case_id"]) for r in results]
    if len(ids) != len(set(ids)):
        problems.append(f"results: a case id appears more than once: {sorted(ids)}")
    if set(ids) != set(range(cases)):
        missing = sorted(set(range(cases)) - set(ids))
        problems.append(f"results: {len(set(ids))} cases with an outcome of {cases}; without one: {missing}")

    designs, baseline = {}, None
    for r in results:
        cid = int(r["case_id"])
        if r["status"] == "done":
            j = objectives(r)
            if not all(math.isfinite(x) for x in j):
                problems.append(f"results: case {cid} done with non-finite metrics {j}")
            if r["is_baseline"] == "1":
                baseline = j
            else:
                designs[cid] = j
        elif r["status"] == "failed":
            if not r["failure_kind"] or not r["failure_message"]:
                problems.append(f"results: case {cid} failed without a reason: {dict(r)}")
        else:
            problems.append(f"results: case {cid} has status {r['status']!r}, not done or failed")
    if baseline is None:
        problems.append("results: the baseline (case 0) is not done")

    front = {int(r["case_id"]) for r in pareto}
    expected = brute_force_front(designs)
    if not front:
        problems.append("pareto: the exported front is empty")
    if len(front) != len(pareto):
        problems.append("pareto: a case id appears more than once")
    if front != expected:
        problems.append(f"pareto: front {sorted(front)} != brute-force front {sorted(expected)}")
    flagged = {int(r["case_id"]) for r in results if r["on_front"] == "1"}
    if flagged != expected:
        problems.append(f"results: on_front flags {sorted(flagged)} != brute-force front {sorted(expected)}")
    for r in pareto:
        cid = int(r["case_id"])
        if cid in designs and objectives(r) != designs[cid]:
            problems.append(f"pareto: case {cid} metrics differ from its results row")

    selected = [int(r["case_id"]) for r in pareto if r["selected"] == "1"]
    if baseline is not None and expected:
        want = closest_to_reference(expected, designs, baseline)
        if selected != [want]:
            problems.append(f"pareto: selected {selected}, brute force selects [{want}]")

    done = sum(1 for r in results if r["status"] == "done")
    failed = sum(1 for r in results if r["status"] == "failed")
    print(f"check_front: {len(results)} outcomes ({done} done, {failed} failed) of {cases} cases; "
          f"front {sorted(front)}, brute force {sorted(expected)}, selected {selected}")
    return problems


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(argv[1], argv[2], int(argv[3]))
    for p in problems:
        print(f"check_front: FAIL {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
