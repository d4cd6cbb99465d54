#!/usr/bin/env python3
"""The solver's accuracy bar for chaotic runs, judged over ensembles (docs/verification.md).

A BNES run over 10 s is chaotic: a change of the current by 1e-4 moves its objectives by
several percent, so no scheme matches a reference run by run. What a study needs is that a
scheme gets each design's *distribution* right. So every design runs under K scenarios
(the current scaled by 1 + e_k, e_k ~ N(0, spread), seeded; the same scenarios for every
design and every scheme), by the candidate and by the fine reference, and per design and
objective

    z = (mean_candidate - mean_reference) / sqrt(se_candidate^2 + se_reference^2).

The candidate passes when, for every objective, the mean of z^2 over the designs is at most
2 (an unbiased scheme gives about 1), and the Spearman rank correlation of its design means
with the reference's is no lower than that of a second, independently drawn reference
ensemble (other scenarios) minus 0.05.

The bar must be able to fail and to pass: controls are the candidate at twice its step
(`auto*2`, expected to fail) and the reference scheme at half its step (`rk4c@1.25e-5`,
expected to pass).

The reference ensembles are costly (about 40 minutes each on 2 cores). They are stored under
--work with the vivfarm revision and the settings that made them and reused while the
settings match; --recompute redoes them (do so when the model changes). The repository
ships the two for the default settings (bench/data/ensemble_accuracy/), which seed an empty
--work.

Candidates: `SCHEME` (its own step), `SCHEME@DT` (a fixed step, s), `SCHEME*F` (F times the
step the scheme chooses for each design, read from a short run).

Run: bench/ensemble_accuracy.py --vivfarm build/bin/vivfarm --candidate auto --candidate auto*2
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OBJECTIVES = ["abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"]
REFERENCE = "rk4c@2.5e-5"


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"ensemble_accuracy: {' '.join(cmd)} failed ({out.returncode}):\n{out.stderr[-2000:]}")
    return out.stdout


def study_spec(designs, seed):
    """examples/studies/p1.toml with `designs` designs (masses 3-5 kg, log10 EA in [6, 10]), paths absolute."""
    text = open(os.path.join(ROOT, "examples/studies/p1.toml")).read()
    text = re.sub(r"(?m)^n_designs = \d+", f"n_designs = {designs}", text)
    text = re.sub(r"(?m)^mass = \d+", f"mass = {designs}", text)
    text = re.sub(r"(?m)^seed = \d+", f"seed = {seed}", text)
    return text.replace('"../decks/', '"' + os.path.join(ROOT, "examples/decks") + "/")


def scaled_current(text, factor):
    """A Currents 2 file with every velocity times `factor` (lines 7 on: t, then velocities)."""
    lines = text.split("\n")
    out = lines[:6]
    for line in lines[6:]:
        fields = line.split()
        out.append(" ".join([fields[0]] + [repr(float(v) * factor) for v in fields[1:]]) if fields else line)
    return "\n".join(out)


def scenarios(work, tag, seed, count, spread):
    base = open(os.path.join(ROOT, "examples/decks/p1/current_profile_dynamic.txt")).read()
    rng = random.Random(seed)
    paths = []
    for k in range(count):
        path = os.path.join(work, f"current_{tag}_{k}.txt")
        if not os.path.exists(path):
            open(path, "w").write(scaled_current(base, 1 + spread * rng.gauss(0, 1)))
        else:
            rng.gauss(0, 1)
        paths.append(path)
    return paths


def objectives(metrics):
    return [abs(metrics["E_drag"]), abs(metrics["E_VIV"])] + list(metrics["P2P"])


def parse_candidate(text):
    m = re.fullmatch(r"([a-z0-9-]+)(?:@([0-9.eE+-]+)|\*([0-9.eE+-]+))?", text)
    if not m:
        sys.exit(f"ensemble_accuracy: candidate {text!r}: expected SCHEME, SCHEME@DT or SCHEME*F")
    return m.group(1), (float(m.group(2)) if m.group(2) else None), (float(m.group(3)) if m.group(3) else None)


class Ensemble:
    """Runs of `candidate` for every design under every scenario, stored in `path`."""

    def __init__(self, a, db, candidate, currents, tag, revision):
        self.a, self.db, self.candidate, self.currents = a, db, candidate, currents
        self.path = os.path.join(a.work, f"ensemble_{candidate.replace('*', 'x').replace('@', '_at_')}_{tag}.json")
        self.settings = {"candidate": candidate, "designs": a.designs, "scenarios": len(currents),
                         "spread": a.spread, "tag": tag, "t_end": a.t_end, "design_seed": a.design_seed}
        self.runs = {}
        if os.path.exists(self.path) and not a.recompute:
            stored = json.load(open(self.path))
            if stored["settings"] == self.settings:
                self.runs = stored["runs"]
                if stored["revision"] != revision:
                    print(f"  {candidate} ({tag}): stored by {stored['revision']}, reused "
                          "(--recompute if the model changed since)", flush=True)
        self.revision = revision

    def save(self):
        tmp = self.path + ".tmp"
        json.dump({"revision": self.revision, "settings": self.settings, "runs": self.runs}, open(tmp, "w"))
        os.replace(tmp, self.path)

    def compute(self, pool):
        scheme, dt, factor = parse_candidate(self.candidate)
        steps = {}
        if factor is not None:
            for d in range(1, self.a.designs + 1):
                m = json.loads(run([self.a.vivfarm, "simulate", "--db", self.db, "--case", str(d), "--scheme",
                                    scheme, "--t-end", "0.01", "--json"]))
                steps[d] = m["dt"] * factor
        jobs = {}
        for d in range(1, self.a.designs + 1):
            for k, current in enumerate(self.currents):
                key = f"{d}/{k}"
                if key in self.runs:
                    continue
                cmd = [self.a.vivfarm, "simulate", "--db", self.db, "--case", str(d), "--current", current,
                       "--scheme", scheme, "--t-end", str(self.a.t_end), "--json"]
                step = dt if dt is not None else steps.get(d)
                if step is not None:
                    cmd += ["--dt", repr(step)]
                jobs[pool.submit(run, cmd)] = key
        done = 0
        for future in concurrent.futures.as_completed(jobs):
            self.runs[jobs[future]] = objectives(json.loads(future.result()))
            done += 1
            if done % 10 == 0 or done == len(jobs):
                print(f"  {self.candidate} ({self.settings['tag']}): {done}/{len(jobs)} runs", flush=True)
                self.save()
        self.save()

    def samples(self, design, objective):
        return [self.runs[f"{design}/{k}"][objective] for k in range(len(self.currents))]


def mean(xs):
    return sum(xs) / len(xs)


def stderr(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs))


def ranks(xs):
    order = sorted(range(len(xs)), key=lambda i: xs[i])
    r = [0.0] * len(xs)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and xs[order[j + 1]] == xs[order[i]]:
            j += 1
        for t in range(i, j + 1):
            r[order[t]] = (i + j) / 2
        i = j + 1
    return r


def spearman(xs, ys):
    rx, ry = ranks(xs), ranks(ys)
    mx, my = mean(rx), mean(ry)
    num = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    return num / math.sqrt(sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry))


def judge(cand, ref, ref2, designs):
    """Per objective: mean z^2, the rank correlations, and pass or fail."""
    rows = []
    ok = True
    for j, name in enumerate(OBJECTIVES):
        z2 = []
        cm, rm, r2m = [], [], []
        for d in range(1, designs + 1):
            c, r, r2 = cand.samples(d, j), ref.samples(d, j), ref2.samples(d, j)
            se = math.sqrt(stderr(c) ** 2 + stderr(r) ** 2)
            z2.append(((mean(c) - mean(r)) / se) ** 2 if se > 0 else 0.0)
            cm.append(mean(c)), rm.append(mean(r)), r2m.append(mean(r2))
        mz2, rho, rho_ref = mean(z2), spearman(cm, rm), spearman(r2m, rm)
        passed = mz2 <= 2 and rho >= rho_ref - 0.05
        ok = ok and passed
        rows.append((name, mz2, rho, rho_ref, passed))
    return ok, rows


def lower_tail(cand, ref, ref2, designs, fraction=0.9):
    """Runs of `cand` whose |E_drag| is below `fraction` of the design's median over both
    reference ensembles: the lower tail the P1 BNES designs show (runs whose VIV builds up
    less), whose share a scheme must get right for the means to agree."""
    count = 0
    for d in range(1, designs + 1):
        pooled = sorted(ref.samples(d, 0) + ref2.samples(d, 0))
        n = len(pooled)
        median = (pooled[(n - 1) // 2] + pooled[n // 2]) / 2
        count += sum(x < fraction * median for x in cand.samples(d, 0))
    return count


def null_fail_rate(ref, ref2, designs, trials, seed=1):
    """How often the bar fails a scheme whose runs come from the reference's own distribution:
    each design's runs of both reference ensembles pooled, split at random into two halves,
    one judged against the other (mean z^2 only). Returns (P(any objective > 2), the
    per-objective mean of mean z^2)."""
    rng = random.Random(seed)
    fails, sums = 0, [0.0] * len(OBJECTIVES)
    pools = {(d, j): ref.samples(d, j) + ref2.samples(d, j) for d in range(1, designs + 1)
             for j in range(len(OBJECTIVES))}
    for _ in range(trials):
        worst = 0.0
        for j in range(len(OBJECTIVES)):
            z2 = 0.0
            for d in range(1, designs + 1):
                pool = pools[(d, j)][:]
                rng.shuffle(pool)
                x, y = pool[:len(pool) // 2], pool[len(pool) // 2:]
                se = math.sqrt(stderr(x) ** 2 + stderr(y) ** 2)
                z2 += ((mean(x) - mean(y)) / se) ** 2 if se > 0 else 0.0
            sums[j] += z2 / designs
            worst = max(worst, z2 / designs)
        fails += worst > 2
    return fails / trials, [x / trials for x in sums]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vivfarm", default=os.path.join(ROOT, "build/bin/vivfarm"))
    ap.add_argument("--candidate", action="append", help="repeatable; default: auto, and the controls")
    ap.add_argument("--designs", type=int, default=20)
    ap.add_argument("--scenarios", type=int, default=16, help="K")
    ap.add_argument("--spread", type=float, default=1e-4)
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--design-seed", type=int, default=20261225)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", default="ensemble-accuracy")
    ap.add_argument("--recompute", action="store_true", help="redo the stored reference ensembles")
    ap.add_argument("--null-trials", type=int, default=1000,
                    help="random splits of the reference's runs that measure the bar's false failures")
    a = ap.parse_args()
    candidates = a.candidate or ["auto", "auto*2", "rk4c@1.25e-5"]
    os.makedirs(a.work, exist_ok=True)
    a.work = os.path.abspath(a.work)
    # The reference ensembles this repository ships (bench/data/ensemble_accuracy/, with the
    # revision and settings that made them) seed an empty work folder; they are used only
    # while the settings match, and --recompute redoes them.
    if not a.recompute:
        for tag in "ab":
            name = f"ensemble_{REFERENCE.replace('@', '_at_')}_{tag}.json"
            shipped, stored = os.path.join(HERE, "data", "ensemble_accuracy", name), os.path.join(a.work, name)
            if os.path.exists(shipped) and not os.path.exists(stored):
                shutil.copyfile(shipped, stored)
                print(f"reference ensemble {tag} from bench/data/ensemble_accuracy/", flush=True)
    revision = run([a.vivfarm, "--version"]).strip()

    spec = os.path.join(a.work, "designs.toml")
    db = os.path.join(a.work, "designs.db")
    text = study_spec(a.designs, a.design_seed)
    if not os.path.exists(db) or open(spec).read() != text:
        open(spec, "w").write(text)
        run([a.vivfarm, "study", "create", spec, "--db", db, "--force"])
    main_currents = scenarios(a.work, "a", 1001, a.scenarios, a.spread)
    other_currents = scenarios(a.work, "b", 2002, a.scenarios, a.spread)

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        print(f"reference {REFERENCE}, two ensembles of {a.designs} x {a.scenarios} runs ...", flush=True)
        ref = Ensemble(a, db, REFERENCE, main_currents, "a", revision)
        ref.compute(pool)
        ref2 = Ensemble(a, db, REFERENCE, other_currents, "b", revision)
        ref2.compute(pool)
        # Calibration: the second reference ensemble judged as if it were a candidate. Its
        # scenarios differ, so its z are draws of the statistic with no bias at all: a mean
        # z^2 near 1 says the standard errors are right, far above it that they are not.
        results = [(f"{REFERENCE} (b)", judge(ref2, ref, ref2, a.designs), ref2)]
        for c in candidates:
            print(f"candidate {c} ...", flush=True)
            e = Ensemble(a, db, c, main_currents, "a", revision)
            e.compute(pool)
            results.append((c, judge(e, ref, ref2, a.designs), e))

    print()
    print(f"P1, {a.designs} designs (masses 3-5 kg, log10 EA in [6, 10]), {a.scenarios} scenarios "
          f"(current x 1 + N(0, {a.spread:g})), {a.t_end:g} s; reference {REFERENCE}; {revision}")
    runs = a.designs * a.scenarios
    print(f"{'candidate':18s} {'objective':11s} {'mean z^2':>9s} {'rho':>7s} {'rho ref2':>9s}  verdict")
    for c, (ok, rows), e in results:
        for name, mz2, rho, rho_ref, passed in rows:
            print(f"{c:18s} {name:11s} {mz2:9.2f} {rho:7.3f} {rho_ref:9.3f}  {'pass' if passed else 'FAIL'}")
        verdict = "calibration (no bias by construction)" if e is ref2 else (
            "PASSES the bar" if ok else "fails the bar")
        print(f"{c:18s} {'(all)':11s} {'':27s}  {verdict}; lower tail "
              f"{lower_tail(e, ref, ref2, a.designs)}/{runs} runs")
    print(f"(lower tail: runs with |E_drag| < 0.9 x the design's median over both reference "
          f"ensembles; reference a has {lower_tail(ref, ref, ref2, a.designs)}/{runs})")
    rate, means = null_fail_rate(ref, ref2, a.designs, a.null_trials)
    print(f"the bar's false failures: the reference's own runs, split at random into two halves "
          f"{a.null_trials} times, fail it {100 * rate:.1f} % of the time (mean z^2 "
          + " ".join(f"{m:.2f}" for m in means) + ")")


if __name__ == "__main__":
    main()
