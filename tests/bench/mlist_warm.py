#!/usr/bin/python3
"""MLIST's warm start (docs/learning.md "The warm start"): on each trajectory MLIST learns at one
payload (cold, from the fit), then at each other payload it learns twice: cold, and started from
the first launch's shaper.toml (--mlist-start). Prints, per case, the cold start's final M, the
runs each took to come within 10 % of it (the baseline counted: the cold start's runs to get
there, the warm start's runs to get there), and whether the warm start took at most half. A
study, not a test.
  tests/bench/mlist_warm.py [--trajectory 1,2] [--learned 60] [--payload 20,100,120] [--out DIR]
"""
import argparse
import concurrent.futures
import os
import sys

from single_launch import launch_single


def launch(args, name, trajectory, payload, extra=()):
    out = os.path.join(args.out, name)
    return out, launch_single(args.launcher, out, ["--trajectory", trajectory, "--payload", str(payload), "--seed",
                                                   str(args.seed), "--mode", "none,mlist", "--trials", str(args.trials),
                                                   *extra])


def mlist_M(summary):
    return [r["M"] for r in summary["runs"] if r["mode"] == "mlist"]


def runs_to(Ms, target):
    """Runs until a trial within `target`, the baseline counted; None when none gets there."""
    return next((k + 2 for k, M in enumerate(Ms) if M <= target), None)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--launcher", default="build/release/deploy/quell-launch")
    p.add_argument("--trajectory", default="1,2")
    p.add_argument("--learned", default=60, type=float)
    p.add_argument("--payload", default="20,100,120")
    p.add_argument("--seed", default=1, type=int)
    p.add_argument("--trials", default=10, type=int)
    p.add_argument("--jobs", default=2, type=int)
    p.add_argument("--out", default="/tmp/quell-mlist-warm")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    trajectories = args.trajectory.split(",")
    payloads = [float(kg) for kg in args.payload.split(",")]
    try:
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            learned = dict(zip(trajectories, pool.map(
                lambda t: launch(args, f"t{t}-learned", t, args.learned), trajectories)))
            jobs = {}
            for t in trajectories:
                start = os.path.join(learned[t][0], "shaper.toml")
                for kg in payloads:
                    jobs[t, kg, "cold"] = pool.submit(launch, args, f"t{t}-{kg:g}-cold", t, kg)
                    jobs[t, kg, "warm"] = pool.submit(launch, args, f"t{t}-{kg:g}-warm", t, kg, ("--mlist-start", start))
            results = {key: job.result()[1] for key, job in jobs.items()}
    except RuntimeError as e:
        print(f"mlist_warm: {e}", file=sys.stderr)
        return 1
    print(f"| traj | kg | cold: final M | cold: runs to within 10 % | warm: first trial's M | warm: final M | "
          f"warm: runs to within 10 % of cold's final | at most half |")
    print("|---|---|---|---|---|---|---|---|")
    met = 0
    for t in trajectories:
        for kg in payloads:
            cold, warm = mlist_M(results[t, kg, "cold"]), mlist_M(results[t, kg, "warm"])
            target = 1.1 * cold[-1]
            n_cold, n_warm = runs_to(cold, target), runs_to(warm, target)
            ok = n_warm is not None and 2 * n_warm <= n_cold
            met += ok
            print(f"| {t} | {kg:g} | {cold[-1]:.4f} | {n_cold} | {warm[0]:.4f} | {warm[-1]:.4f} | "
                  f"{n_warm if n_warm else 'never'} | {'yes' if ok else 'NO'} |")
    print(f"\nthe warm start within 10 % of the cold start's final M in at most half its runs: {met} of "
          f"{len(trajectories) * len(payloads)} (learned at {args.learned:g} kg)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
