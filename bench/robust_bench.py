#!/usr/bin/env python3
"""The winner's curse and the race, measured (docs/robust-studies.md).

On the paper's P1 study with N designs (examples/studies/p1.toml's ranges, 10 s, auto):

1. A plain study: one run per design. Its selected design's one-run change against the
   baseline, beside the same design's mean change over V fresh scenarios (the current
   scaled by 1 + e, e ~ N(0, 1e-4), drawn with a seed the studies never use).
2. The race (min 4, max 32 scenarios, confidence 0.95, tolerance 1 %) with two scenario
   seeds. For each: the selected design, its reported change per objective with its
   interval, and whether the interval covers the design's mean over the same V fresh
   scenarios; the cases it spent against running every design at the maximum.
3. Whether the two selections agree, or cannot be told apart under the fresh scenarios
   (a paired t-test of their norms over them).

Prints a table of figures; writes everything under --work. Takes hours on 2 cores at the
default size (about 2,000 runs of 10 s). Run: bench/robust_bench.py --vivfarm build/bin/vivfarm
"""
import argparse
import csv
import json
import math
import os
import random
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OBJECTIVES = ["abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"]


def run(cmd, **kw):
    out = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if out.returncode != 0:
        sys.exit(f"robust_bench: {' '.join(cmd)} failed ({out.returncode}):\n{out.stderr[-2000:]}")
    return out.stdout


def p1_spec(designs, scenarios=None, budget=0):
    """examples/studies/p1.toml with `designs` designs, its paths absolute; a [scenarios] race if asked."""
    text = open(os.path.join(ROOT, "examples/studies/p1.toml")).read()
    text = re.sub(r"(?m)^n_designs = \d+", f"n_designs = {designs}", text)
    text = re.sub(r"(?m)^mass = \d+", f"mass = {max(1, designs // 10)}", text)
    text = text.replace('"../decks/', '"' + os.path.join(ROOT, "examples/decks") + "/")
    if scenarios is not None:
        text += (
            f"\n[scenarios]\nseed = {scenarios}\n[scenarios.scale]\ndistribution = \"normal\"\nspread = 1e-4\n"
            "[scenarios.race]\nmin = 4\nmax = 32\nconfidence = 0.95\ntolerance = 0.01\n"
            + (f"budget = {budget}\n" if budget > 0 else ""))
    return text


def scaled_current(text, factor):
    """A Currents 2 file with every velocity times `factor` (lines 7 on: t, then velocities)."""
    lines = text.split("\n")
    out = lines[:6]
    for line in lines[6:]:
        fields = line.split()
        if not fields:
            out.append(line)
            continue
        out.append(" ".join([fields[0]] + [repr(float(v) * factor) for v in fields[1:]]))
    return "\n".join(out)


def objectives(metrics):
    return [abs(metrics["E_drag"]), abs(metrics["E_VIV"])] + list(metrics["P2P"])


def simulate(vivfarm, db, case, current):
    out = run([vivfarm, "simulate", "--db", db, "--case", str(case), "--current", current, "--json"])
    return objectives(json.loads(out))


def mean(xs):
    return sum(xs) / len(xs)


def sd(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def fresh_changes(per_scenario, baseline):
    """The mean change (%) per objective over the fresh scenarios: mean J / mean J_baseline - 1."""
    return [(mean([s[j] for s in per_scenario]) / mean([b[j] for b in baseline]) - 1) * 100
            for j in range(len(OBJECTIVES))]


def fresh_change_se(per_scenario, baseline):
    """The jackknife standard error (%) of each fresh_changes value, paired over the scenarios."""
    n = len(per_scenario)
    out = []
    for j in range(len(OBJECTIVES)):
        loo = [(mean([s[j] for i, s in enumerate(per_scenario) if i != k]) /
                mean([b[j] for i, b in enumerate(baseline) if i != k]) - 1) * 100 for k in range(n)]
        m = mean(loo)
        out.append(math.sqrt((n - 1) / n * sum((v - m) ** 2 for v in loo)))
    return out


def t975(dof):
    """Student's t at 0.975 (Cornish-Fisher in 1/dof; within 2e-3 from 5 degrees of freedom)."""
    z = 1.959963984540054
    return (z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * dof ** 3))


def norms(per_scenario, baseline):
    """Each scenario's norm of J over the baseline's J under that scenario."""
    return [math.sqrt(sum((s[j] / b[j]) ** 2 for j in range(len(s)))) for s, b in zip(per_scenario, baseline)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vivfarm", default=os.path.join(ROOT, "build/bin/vivfarm"))
    ap.add_argument("--designs", type=int, default=100)
    ap.add_argument("--fresh", type=int, default=32, help="validation scenarios")
    ap.add_argument("--seeds", default="101,202", help="the two races' scenario seeds")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--work", default="robust-bench")
    ap.add_argument("--plain-only", action="store_true", help="only the winner's curse of the plain study")
    ap.add_argument("--budget-fraction", type=float, default=0,
                    help="give the races a budget of this fraction of the fixed maximum's cases (0: none)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)

    # 1. The plain study.
    plain_spec = os.path.join(work, "plain.toml")
    open(plain_spec, "w").write(p1_spec(a.designs))
    plain_db = os.path.join(work, "plain.db")
    print(f"plain study: {a.designs} designs, one run each ...", flush=True)
    run([a.vivfarm, "run", plain_spec, "--db", plain_db, "--workers", str(a.workers)])
    run([a.vivfarm, "export", "pareto", "--db", plain_db, "-o", os.path.join(work, "plain_front.csv")])
    front = list(csv.DictReader(open(os.path.join(work, "plain_front.csv"))))
    plain_selected = next(r for r in front if r["selected"] == "1")
    plain_id = int(plain_selected["case_id"])
    plain_change = [float(plain_selected[f"d_{o}_pct"]) for o in OBJECTIVES]

    # The fresh scenarios: a seed the studies never use.
    base_current = open(os.path.join(ROOT, "examples/decks/p1/current_profile_dynamic.txt")).read()
    rng = random.Random(987654321)
    fresh = []
    for k in range(a.fresh):
        path = os.path.join(work, f"fresh_{k}.txt")
        open(path, "w").write(scaled_current(base_current, 1 + 1e-4 * rng.gauss(0, 1)))
        fresh.append(path)
    # Runs under the fresh scenarios are kept in the work folder: a second call of the
    # benchmark (after an interruption, or with other seeds) reuses them.
    cache_path = os.path.join(work, "fresh_runs.json")
    cache = {int(k): v for k, v in json.load(open(cache_path)).items()} if os.path.exists(cache_path) else {}

    def under_fresh(case):
        if case not in cache or len(cache[case]) != len(fresh):
            print(f"  case {case} under {a.fresh} fresh scenarios ...", flush=True)
            cache[case] = [simulate(a.vivfarm, plain_db, case, f) for f in fresh]
            json.dump(cache, open(cache_path + ".tmp", "w"))
            os.replace(cache_path + ".tmp", cache_path)
        return cache[case]

    baseline_fresh = under_fresh(0)
    plain_fresh = fresh_changes(under_fresh(plain_id), baseline_fresh)
    if a.plain_only:
        print(f"plain study, {a.designs} designs, selected case {plain_id}; {a.fresh} fresh scenarios:")
        for o, c, f in zip(OBJECTIVES, plain_change, plain_fresh):
            print(f"  {o:11s} one run {c:+7.2f} %   fresh mean {f:+7.2f} %")
        return

    # 2. The races.
    races = []
    fixed_max = (a.designs + 1) * 32
    budget = int(a.budget_fraction * fixed_max)
    suffix = f"_budget{budget}" if budget > 0 else ""
    for seed in [int(s) for s in a.seeds.split(",")]:
        spec = os.path.join(work, f"race_{seed}{suffix}.toml")
        open(spec, "w").write(p1_spec(a.designs, seed, budget))
        db = os.path.join(work, f"race_{seed}{suffix}.db")
        print(f"race with scenario seed {seed} ...", flush=True)
        run([a.vivfarm, "run", spec, "--db", db, "--workers", str(a.workers)])
        status = json.loads(run([a.vivfarm, "status", "--db", db, "--json"]))
        sel = status["selected"]
        design = sel["design_id"]
        change = sel["change_against_baseline"]
        validation = fresh_changes(under_fresh(design), baseline_fresh)
        validation_se = fresh_change_se(under_fresh(design), baseline_fresh)
        races.append({"seed": seed, "design": design, "change": change, "fresh": validation,
                      "fresh_se": validation_se,
                      "cases": status["cases"]["total"], "robust": status["robust"]})

    # 3. Agreement under the fresh scenarios.
    a_id, b_id = races[0]["design"], races[1]["design"]
    diffs = [x - y for x, y in zip(norms(under_fresh(a_id), baseline_fresh), norms(under_fresh(b_id), baseline_fresh))]
    t = mean(diffs) / (sd(diffs) / math.sqrt(len(diffs))) if a_id != b_id and sd(diffs) > 0 else 0.0

    print()
    print(f"P1, {a.designs} designs, 10 s, auto; validation: {a.fresh} fresh scenarios (scale 1 + N(0, 1e-4))"
          + (f"; races' budget {budget} cases" if budget > 0 else ""))
    print("winner's curse, plain study (one run per design):")
    print(f"  selected case {plain_id}: " + ", ".join(
        f"{o} one run {c:+.1f} % / fresh mean {f:+.1f} %" for o, c, f in zip(OBJECTIVES, plain_change, plain_fresh)))
    for r in races:
        print(f"race, scenario seed {r['seed']}: design {r['design']}, {r['cases']} cases "
              f"({100 * r['cases'] / ((a.designs + 1) * 32):.1f} % of {(a.designs + 1) * 32} at the maximum), "
              f"rounds {r['robust']['round'] + 1}, ended {r['robust']['ending']}, p_best {r['robust']['p_best']:.2f}")
        # The fresh mean is an estimate too: beside coverage, the difference of the two
        # estimates in units of its standard error (the reported interval's half-width over
        # Student's t at the race's scenarios, and the fresh mean's jackknife error).
        covered = consistent = 0
        n = r["robust"]["scenarios_per_design"]
        for o, f, fse in zip(OBJECTIVES, r["fresh"], r["fresh_se"]):
            c = r["change"][o]
            inside = c["low"] is not None and c["low"] <= f <= c["high"]
            covered += inside
            rse = (c["high"] - c["low"]) / (2 * t975(n - 1))
            z = (c["pct"] - f) / math.sqrt(rse ** 2 + fse ** 2)
            consistent += abs(z) < 1.96
            print(f"  {o:11s} reported {c['pct']:+7.2f} % [{c['low']:+7.2f}, {c['high']:+7.2f}]  fresh mean {f:+7.2f} "
                  f"+- {fse:4.2f} %  {'covered' if inside else 'NOT covered'}, z {z:+5.2f}")
        print(f"  intervals covering the fresh mean: {covered} of {len(OBJECTIVES)}; "
              f"differences within 1.96 standard errors: {consistent} of {len(OBJECTIVES)}")
    verdict = "the same design" if a_id == b_id else (
        f"designs {a_id} and {b_id}, paired t of their fresh norms {t:+.2f} over {len(diffs)} scenarios: " +
        ("cannot be told apart (|t| < 2.04, 95 %)" if abs(t) < 2.04 else "told apart"))
    print(f"the two races selected {verdict}")


if __name__ == "__main__":
    main()
