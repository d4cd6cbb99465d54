#!/usr/bin/env python3
"""Writes the paper's dynamic current profiles P1, P2, P3 as MoorDyn `Currents 2` files.

U(z, t) = Upeak * s(z) * g(t), ux only (uy = uz = 0), with
  g(t) = min(t/2, 1) * (0.85 + 0.15 sin(2 pi t / 5))
  P1: Upeak = 2.0 m/s, s(z) = exp(z/40)
  P2: Upeak = 3.0 m/s, s(z) = exp(z/40)
  P3: Upeak = 3.0 m/s, s(z) = exp(z/5)
(docs: /work/shared/spec/solver.md section 5; the paper, section 4.2).

The grid is z every 1 m from -25 to 0 and t every 0.05 s from 0 to 10.5 s. MoorDyn wraps
the time axis after the last row, so the table runs past the 10 s of the study.
Numbers are printed with 10 significant digits (%.10g); P1 comes out byte for byte equal
to the MoorDyn reference run's file (shared/reference/p1_baseline/current_profile_dynamic.txt).

File layout (MoorDyn's current_profile_dynamic.txt): lines 1-4 are free text, line 5 the
z levels, line 6 free text, then one row per time: t ux(z1..zn) uy(z1..zn) uz(z1..zn).

Usage: make_current_profile.py P1|P2|P3 [-o FILE]   (default: stdout)
       make_current_profile.py --all DIR           (writes DIR/p1/, DIR/p2/, DIR/p3/)
"""
import argparse
import math
import os
import sys

PROFILES = {
    # name: (Upeak m/s, depth scale of s(z) = exp(z/scale) in m, description)
    "P1": (2.0, 40.0, "moderate, reaches the seabed"),
    "P2": (3.0, 40.0, "intense"),
    "P3": (3.0, 5.0, "surface dominated"),
}
Z_LEVELS = list(range(-25, 1))      # m, every 1 m from the seabed to the surface
DT = 0.05                           # s, row spacing
N_ROWS = 211                        # rows t = 0, 0.05, ..., 10.50 s


def ramp(t):
    """g(t): a 2 s linear ramp times a slow 5 s modulation (dimensionless)."""
    return min(t / 2.0, 1.0) * (0.85 + 0.15 * math.sin(2.0 * math.pi * t / 5.0))


def profile_text(name):
    upeak, scale, _ = PROFILES[name]
    t_last = (N_ROWS - 1) * DT
    out = [
        "--- MoorDyn dynamic current profile (Currents 2) ---",
        "U(z,t) = Upeak*s(z)*g(t); profile %s: Upeak=%g m/s, s(z)=exp(z/%g), "
        "g(t)=min(t/2,1)*(0.85+0.15*sin(2*pi*t/5)); ux only, uy=uz=0" % (name, upeak, scale),
        "line 5: z levels (m); then rows: t ux(z1..z%d) uy(z1..z%d) uz(z1..z%d)"
        % ((len(Z_LEVELS),) * 3),
        "rows are written every %.2f s from 0 to %.2f s (past 10 s only to avoid the periodic "
        "wrap of the time grid at its last sample)" % (DT, t_last),
        " ".join(str(z) for z in Z_LEVELS),
        "t(s) ux(z1..z%d) uy(z1..z%d) uz(z1..z%d)" % ((len(Z_LEVELS),) * 3),
    ]
    zeros = " ".join("0" for _ in Z_LEVELS)
    for k in range(N_ROWS):
        t = k * DT
        g = ramp(t)
        ux = " ".join("%.10g" % (upeak * math.exp(z / scale) * g) for z in Z_LEVELS)
        out.append("%.2f %s %s %s" % (t, ux, zeros, zeros))
    return "\n".join(out) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("profile", nargs="?", choices=sorted(PROFILES))
    parser.add_argument("-o", "--output", help="output file (default: stdout)")
    parser.add_argument("--all", metavar="DIR",
                        help="write DIR/p1/, DIR/p2/, DIR/p3/current_profile_dynamic.txt")
    args = parser.parse_args(argv)
    if args.all:
        for name in sorted(PROFILES):
            folder = os.path.join(args.all, name.lower())
            os.makedirs(folder, exist_ok=True)
            with open(os.path.join(folder, "current_profile_dynamic.txt"), "w") as f:
                f.write(profile_text(name))
        return 0
    if not args.profile:
        parser.error("give a profile (P1, P2, P3) or --all DIR")
    text = profile_text(args.profile)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
