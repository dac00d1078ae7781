#!/usr/bin/python3
"""MLIST against the fixed shapers and LIST on a set of cases: one single-process launch per
case with every mode, then a table (M / M_none, / best fixed, / list, trials, duration, ...) and
whether each case meets docs/learning.md's targets. A study, not a test (CI does not run it).
  tests/bench/mlist_table.py [--launcher build/release/deploy/quell-launch] [--cases all|quick]
      [--trajectory 1,2] [--payload 0,60,120] [--seed 1] [--jobs 2] [--out DIR]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

FIXED = ["ist", "tvist", "zv", "zvd", "mzv", "ei", "2hump_ei", "3hump_ei"]


def cases(args):
    if args.cases == "all":
        out = [(t, kg, 1) for t in (1, 2) for kg in range(0, 121, 20)]
        out += [(t, kg, s) for s in (2, 3) for t in (1, 2) for kg in (0, 60, 120)]
        return out
    return [(t, kg, s) for t in args.trajectory for kg in args.payload for s in args.seed]


def run_case(args, case):
    t, kg, seed = case
    out = os.path.join(args.out, f"t{t}-{kg}kg-s{seed}")
    cmd = [args.launcher, "--deployment", "single", "--trajectory", str(t), "--payload", str(kg), "--seed", str(seed),
           "--mode", ",".join(["none"] + FIXED + ["list", "mlist"]), "--out", out, "--no-plots"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(os.path.join(out, "summary.json")) as f:
        return case, json.load(f)


def row(case, summary):
    runs = summary["runs"]
    m_none = runs[0]["M"]
    fixed = {r["mode"]: r["M"] for r in runs if r["mode"] in FIXED}
    best_mode = min(fixed, key=fixed.get)
    lst = [r for r in runs if r["mode"] == "list"]
    ml = [r for r in runs if r["mode"] == "mlist"]
    m_list = lst[-1]["M"]
    m_ml = ml[-1]["M"]
    first = ml[0]["M"]
    worst = max(r["M"] for r in ml)
    within = next(k + 1 for k, r in enumerate(ml) if r["M"] <= 1.1 * m_ml)
    dur = max((max(a["T"]) if a["T"] else 0) for a in ml[-1]["shaper"].values() if a["type"] == "mlist")
    return {
        "case": case, "M_none": m_none, "best": fixed[best_mode], "best_mode": best_mode, "list": m_list,
        "mlist": m_ml, "trials": len(ml), "within10": within, "first": first, "worst": worst, "duration_ms": 1e3 * dur,
        "settling_s": summary["result"]["mlist_settling_s"], "ei3_settling_s": next(
            r["settling_s"] for r in runs if r["mode"] == "3hump_ei"),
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
    print("| traj | kg | seed | M_none | best fixed | list | mlist | / M_none | / best | / list | trials | within 10 % "
          "| first | worst / first | duration [ms] | settling [s] (3hump_ei) | ok |")
    print("|" + "---|" * 17)
    fails = 0
    for case, summary in results:
        r = row(case, summary)
        ok = (r["mlist"] <= 0.7 * r["best"] and r["mlist"] <= 0.15 * r["M_none"] and r["mlist"] <= r["list"]
              and r["worst"] <= 1.5 * r["first"] and r["mlist"] <= r["first"])
        fails += not ok
        t, kg, seed = case
        print(f"| {t} | {kg} | {seed} | {r['M_none']:.3f} | {r['best']:.3f} ({r['best_mode']}) | {r['list']:.3f} | "
              f"{r['mlist']:.4f} | {r['mlist'] / r['M_none']:.3f} | {r['mlist'] / r['best']:.2f} | "
              f"{r['mlist'] / r['list']:.2f} | {r['trials']} | {r['within10']} | {r['first']:.3f} | "
              f"{r['worst'] / r['first']:.2f} | {r['duration_ms']:.0f} | {r['settling_s']:.2f} ({r['ei3_settling_s']:.2f}) | "
              f"{'yes' if ok else 'NO'} |")
    print(f"\n{len(results) - fails} of {len(results)} cases meet every target")


if __name__ == "__main__":
    main()
