#!/usr/bin/python3
"""MLIST at each standard shaper's delay (docs/learning.md "The delay budget"): for each case, one
launch runs the standard robust shapers (ZVD, EI, 2-hump EI, 3-hump EI), and one launch per
shaper runs MLIST with `mlist.max_delay` set to that shaper (its duration at the lowest
identified mode). Prints, per case and budget, the shaper's M and delay beside MLIST's, and
draws M against the added delay for every case (DIR/fig-mlist-delay.png). A study, not a test.
  tests/bench/mlist_delay.py [--trajectory 1,2] [--payload 0,60,120] [--seed 1] [--out DIR]
"""
import argparse
import concurrent.futures
import os
import sys

from single_launch import launch_single

SHAPERS = ["zvd", "ei", "2hump_ei", "3hump_ei"]
AXES = ("theta1", "theta2", "theta3")


def last_impulse_s(run):
    return max((run["shaper"][a]["T"][-1] for a in AXES if run["shaper"][a]["T"]), default=0.0)


def launch(args, case, modes, budget=None):
    trajectory, payload = case
    name = f"t{trajectory}-{payload}-" + (budget or "fixed")
    out = os.path.join(args.out, name)
    cmd = ["--trajectory", trajectory, "--payload", payload, "--seed", str(args.seed), "--mode", modes, "--trials",
           str(args.trials)]
    if budget:
        cmd += ["--set", f"mlist.max_delay={budget}"]
    return launch_single(args.launcher, out, cmd)


def final(summary, mode):
    return [r for r in summary["runs"] if r["mode"] == mode][-1]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--launcher", default="build/release/deploy/quell-launch")
    p.add_argument("--trajectory", default="1,2")
    p.add_argument("--payload", default="0,60,120")
    p.add_argument("--seed", default=1, type=int)
    p.add_argument("--trials", default=10, type=int)
    p.add_argument("--jobs", default=2, type=int)
    p.add_argument("--out", default="/tmp/quell-mlist-delay")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cases = [(t, kg) for t in args.trajectory.split(",") for kg in args.payload.split(",")]
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for case in cases:
            jobs[case, None] = pool.submit(launch, args, case, "none," + ",".join(SHAPERS))
            for shaper in SHAPERS:
                jobs[case, shaper] = pool.submit(launch, args, case, "none,mlist", shaper)
        try:
            results = {key: job.result() for key, job in jobs.items()}
        except RuntimeError as e:
            print(f"mlist_delay: {e}", file=sys.stderr)
            return 1
    print("| traj | kg | budget | its M | its delay [ms] | mlist M | mlist delay [ms] | mlist / its M | below |")
    print("|---|---|---|---|---|---|---|---|---|")
    below = 0
    curves = {}
    for case in cases:
        fixed = results[case, None]
        for shaper in SHAPERS:
            run, learned = final(fixed, shaper), results[case, shaper]
            m = final(learned, "mlist")
            ok = m["M"] < run["M"]
            below += ok
            curves.setdefault(case, []).append((shaper, last_impulse_s(run), run["M"], last_impulse_s(m), m["M"]))
            print(f"| {case[0]} | {case[1]} | {shaper} | {run['M']:.4f} | {1e3 * last_impulse_s(run):.0f} | "
                  f"{m['M']:.4f} | {1e3 * last_impulse_s(m):.0f} | {m['M'] / run['M']:.2f} | {'yes' if ok else 'NO'} |")
    print(f"\nMLIST below the standard shaper at that shaper's own delay in {below} of {len(cases) * len(SHAPERS)}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib missing: no plot)")
        return 0
    cols = min(3, len(cases))
    rows = (len(cases) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), squeeze=False)
    for ax, case in zip(axes.flat, cases):
        points = curves[case]
        ax.plot([1e3 * p[3] for p in points], [p[4] for p in points], "o-", color="#d62728", label="mlist")
        for shaper, d, M, _, _ in points:
            ax.plot(1e3 * d, M, "s", color="#1f77b4")
            ax.annotate(shaper, (1e3 * d, M), textcoords="offset points", xytext=(4, 3), fontsize=7)
        ax.set_yscale("log")
        ax.set_title(f"trajectory {case[0]}, {case[1]} kg", fontsize=9)
        ax.set_xlabel("added delay [ms]")
        ax.set_ylabel("M [m/s]")
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    for ax in list(axes.flat)[len(cases):]:
        ax.axis("off")
    fig.suptitle("MLIST at each standard shaper's delay (squares: the shapers)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(args.out, "fig-mlist-delay.png")
    fig.savefig(path, dpi=110)
    print(f"(plot: {path})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
