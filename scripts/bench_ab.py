#!/usr/bin/env python3
"""Compares two mavmpc binaries' solve times on one machine: alternates `mavmpc bench` runs of
A and B (so both see the same load) and prints, per case, the minimum and the median over the
rounds of each run's p50, and the change of B against A.

  scripts/bench_ab.py OLD_MAVMPC NEW_MAVMPC --controller nmpc --horizon 20 --qp-method condensed \
      --repetitions 300 --rounds 6

The minimum over rounds is the figure least disturbed by other processes on a shared machine;
the median says how much the rounds spread."""
import argparse
import statistics
import subprocess
import sys

CASES = ["at the reference, warm", "2 m away in x, warm", "10 m away in x, cold", "closed loop"]


def p50s(binary, args):
    cmd = [binary, "bench", "--controller", args.controller, "--horizon", str(args.horizon),
           "--qp-method", args.qp_method, "--repetitions", str(args.repetitions)]
    try:
        run = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"bench_ab.py: cannot run {binary}: {e.strerror}")
    if run.returncode != 0:
        sys.exit(f"bench_ab.py: {' '.join(cmd)} failed:\n{run.stderr}")
    out = {}
    for line in run.stdout.splitlines():
        for case in CASES:
            if line.startswith(case):
                # mean p50 p99 max | fb p50 fb p99 | prep p50 prep p99 | iters: p50 is 11th from the end
                out[case] = float(line.split()[-11])
    missing = [c for c in CASES if c not in out]
    if missing:
        sys.exit(f"bench_ab.py: no row {missing} in the output of {' '.join(cmd)}")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("a", help="the first mavmpc binary (the base)")
    ap.add_argument("b", help="the second mavmpc binary")
    ap.add_argument("--controller", required=True, choices=["lmpc", "nmpc", "pid"])
    ap.add_argument("--horizon", type=int, default=20)
    ap.add_argument("--qp-method", default="auto", choices=["auto", "condensed", "riccati"])
    ap.add_argument("--repetitions", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=6)
    args = ap.parse_args()
    if args.rounds < 1:
        sys.exit(f"bench_ab.py: --rounds {args.rounds}: at least 1")
    runs = {"a": [], "b": []}
    for _ in range(args.rounds):
        runs["a"].append(p50s(args.a, args))
        runs["b"].append(p50s(args.b, args))
    print(f"{args.controller} N = {args.horizon}, {args.qp_method}, {args.repetitions} calls per "
          f"case, {args.rounds} rounds: p50 [us], min (median) over the rounds")
    for case in CASES:
        a = [r[case] for r in runs["a"]]
        b = [r[case] for r in runs["b"]]
        print(f"  {case:24s} A {min(a):8.2f} ({statistics.median(a):8.2f})   "
              f"B {min(b):8.2f} ({statistics.median(b):8.2f})   B/A {min(b) / min(a) - 1:+.1%}")


if __name__ == "__main__":
    main()
