#!/usr/bin/python3
"""MLIST against the fixed shapers and LIST on a set of cases: one single-process launch per
case with every mode, then a table (M / M_none, / best fixed, / list, trials, duration, ...) and
whether each case meets docs/learning.md's targets. A study, not a test (CI does not run it).
  tests/bench/mlist_table.py [--launcher build/release/deploy/quell-launch] [--cases all|given]
      [--trajectory 1,2] [--payload 0,60,120] [--seed 1] [--jobs 2] [--out DIR]
--cases all: both trajectories at 0-120 kg (seed 1) and at 0, 60, 120 kg (seeds 2, 3); given: the
product of --trajectory, --payload and --seed.
"""
import argparse
import concurrent.futures
import os
import sys

from single_launch import launch_single

FIXED = ["ist", "tvist", "zv", "zvd", "mzv", "ei", "2hump_ei", "3hump_ei"]
# "Never ending worse than its first trial" allows the sensor noise between two runs of one
# shaper: the final trial repeats the best, which may be the first, with other noise.
FIRST_NOISE = 1.01


def cases(args):
    if args.cases not in ("all", "given"):
        sys.exit(f"mlist_table.py: --cases must be all or given, not {args.cases!r}")
    if args.cases == "all":
        out = [(t, kg, 1) for t in (1, 2) for kg in range(0, 121, 20)]
        out += [(t, kg, s) for s in (2, 3) for t in (1, 2) for kg in (0, 60, 120)]
        return out
    return [(t, kg, s) for t in args.trajectory for kg in args.payload for s in args.seed]


def run_case(args, case):
    t, kg, seed = case
    out = os.path.join(args.out, f"t{t}-{kg}kg-s{seed}")
    try:
        return case, launch_single(args.launcher, out, ["--trajectory", str(t), "--payload", str(kg), "--seed",
                                                        str(seed), "--mode", ",".join(["none"] + FIXED + ["list", "mlist"])])
    except RuntimeError as e:
        raise SystemExit(f"mlist_table: {e}")


def last_impulse_s(run):
    return max((a["T"][-1] if a["T"] else 0) for a in run["shaper"].values())


def row(case, summary):
    runs, result = summary["runs"], summary["result"]
    ml = [r for r in runs if r["mode"] == "mlist"]
    ei3 = next(r for r in runs if r["mode"] == "3hump_ei")
    return {
        "case": case, "M_none": result["M_none"], "best": result["M_best_fixed"], "best_mode": result["best_fixed"],
        "list": result["M_list"], "mlist": result["M_mlist"], "trials": result["mlist_trials"],
        "within10": result["mlist_trials_to_10pct"], "first": ml[0]["M"], "worst": max(r["M"] for r in ml),
        "duration_ms": 1e3 * result["mlist_duration_s"], "ei3_duration_ms": 1e3 * last_impulse_s(ei3),
        "settling_s": result["mlist_settling_s"], "ei3_settling_s": ei3["settling_s"],
    }


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--launcher", default="build/release/deploy/quell-launch")
    p.add_argument("--cases", default="all")
    p.add_argument("--trajectory", default="1,2", type=lambda s: [int(x) for x in s.split(",")])
    p.add_argument("--payload", default="0,60,120", type=lambda s: [int(x) for x in s.split(",")])
    p.add_argument("--seed", default="1", type=lambda s: [int(x) for x in s.split(",")])
    p.add_argument("--jobs", default=2, type=int)
    p.add_argument("--out", default="/tmp/quell-mlist-table")
    args = p.parse_args()
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda c: run_case(args, c), cases(args)))
    print("| traj | kg | seed | M_none | best fixed | list | mlist | / M_none | / best | / list | trials | trials to 10 % "
          "| first | worst / first | delay [ms] (3hump_ei's) | settling after t_i [s] (3hump_ei's) | ok |")
    print("|" + "---|" * 17)
    fails = 0
    for case, summary in results:
        r = row(case, summary)
        ok = (r["mlist"] <= 0.7 * r["best"] and r["mlist"] <= 0.15 * r["M_none"] and r["mlist"] <= r["list"]
              and r["duration_ms"] <= r["ei3_duration_ms"] + 1e-9
              and r["worst"] <= 1.5 * r["first"] and r["mlist"] <= FIRST_NOISE * r["first"])
        fails += not ok
        t, kg, seed = case
        print(f"| {t} | {kg} | {seed} | {r['M_none']:.3f} | {r['best']:.3f} ({r['best_mode']}) | {r['list']:.3f} | "
              f"{r['mlist']:.4f} | {r['mlist'] / r['M_none']:.3f} | {r['mlist'] / r['best']:.2f} | "
              f"{r['mlist'] / r['list']:.2f} | {r['trials']} | {r['within10']} | {r['first']:.3f} | "
              f"{r['worst'] / r['first']:.2f} | {r['duration_ms']:.0f} ({r['ei3_duration_ms']:.0f}) | "
              f"{r['settling_s']:.2f} ({r['ei3_settling_s']:.2f}) | "
              f"{'yes' if ok else 'NO'} |")
    print(f"\n{len(results) - fails} of {len(results)} cases meet every target")


if __name__ == "__main__":
    main()
