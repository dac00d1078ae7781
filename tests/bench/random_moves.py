#!/usr/bin/python3
"""The random-move benchmark (docs/learning.md "The random-move benchmark"): seeded random moves
(quell/motion/random_move.hpp: 1-3 segments of 0.5-2 s, 1-3 axes moving, anywhere in the joint
ranges, 0-120 kg, a noise seed), each one launch with every fixed shaper, list and mlist; then
per set (tuning, validation) the median, 90th percentile and worst of each mode's M over the best
fixed shaper of its launch, how many moves each mode wins, and the distribution of MLIST's and
LIST's ratios. A study, not a test (CI does not run it).
  tests/bench/random_moves.py [--tuning 1-40] [--validation 1001-1040] [--deployments single]
      [--trials 10] [--jobs 2] [--out DIR] [--table FILE]
--deployments single,processes also runs every move in five processes (each in a private
network namespace when run as root) and compares every run's digest with the single process's.
The tuning set is what learning rules may be designed on; the validation set is judged only.
"""
import argparse
import concurrent.futures
import json
import os
import queue
import shutil
import subprocess
import sys
import threading

import numpy as np

FIXED = ["ist", "tvist", "zv", "zvd", "mzv", "ei", "2hump_ei", "3hump_ei"]
LEARNED = ["list", "mlist"]
MODES = ["none"] + FIXED + LEARNED


def seed_range(text):
    if text == "":
        return []  # no such set this time
    try:
        lo, _, hi = text.partition("-")
        lo, hi = int(lo), int(hi or lo)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a seed range such as 1-40")
    if lo < 0 or hi < lo:
        raise argparse.ArgumentTypeError(f"{text!r}: a range of non-negative seeds, low to high")
    return list(range(lo, hi + 1))


def launch(args, move, deployment, slot):
    out = os.path.join(args.out, f"random-{move['seed']}-{deployment}")
    shutil.rmtree(out, ignore_errors=True)  # the benchmark's own folder: an interrupted run's too
    cmd = [args.launcher, "--deployment", deployment, "--trajectory", move["file"], "--payload",
           str(move["payload_kg"]), "--seed", str(move["noise_seed"]), "--mode", ",".join(MODES), "--trials",
           str(args.trials), "--out", out, "--no-plots", "--overwrite"]
    if deployment == "processes":
        # Its own domain per concurrent launch, and its own network namespace where it can.
        # A longer stall timeout: two five-process launches share two cores.
        cmd += ["--set", f"dds.domain={200 + slot}", "--set", "dds.stall_timeout_ms=5000"]
        if os.geteuid() == 0:
            cmd = ["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$@"', "sh"] + cmd
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    summary = None
    if done.returncode == 0:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    return {"exit": done.returncode, "stderr": done.stderr.strip().splitlines()[-3:], "summary": summary}


def run_move(args, move, slots):
    # A DDS domain of its own while it runs: a slot no other running launch holds.
    slot = slots.get()
    try:
        result = {"move": move, "trials": args.trials}
        for deployment in args.deployments:
            try:
                result[deployment] = launch(args, move, deployment, slot)
            except (OSError, ValueError) as e:
                result[deployment] = {"exit": -1, "stderr": [f"{type(e).__name__}: {e}"], "summary": None}
        return result
    finally:
        slots.put(slot)


def ratios(summary, trials):
    r = summary["result"]
    best = r["M_best_fixed"]
    M = {}
    for run in summary["runs"]:
        M[run["mode"]] = run["M"]  # a learning mode's last run is its final trial
    out = {m: M[m] / best for m in FIXED + LEARNED}
    runs = [run for run in summary["runs"] if run["mode"] == "mlist"]
    ml = [run["M"] for run in runs]
    learning = [run for run in runs if run["mlist"]["step"] != "best"]
    last = learning[-1] if learning else None
    return out, {"stopped_early": len(runs) < trials,
                 "last_off": abs(last["M"] - last["mlist"]["predicted_M"]) / last["mlist"]["predicted_M"] if last else 0,
                 "mlist_final_over_first": ml[-1] / ml[0],
                 "M_none": r["M_none"], "best": best, "best_mode": r["best_fixed"], "M": M,
                 "mlist_trials": r["mlist_trials"], "mlist_worst_over_first": max(ml) / ml[0],
                 "mlist_over_none": M["mlist"] / r["M_none"]}


# Moves whose unshaped M is below this [m/s] (a few times the sensor noise's own M) are reported,
# not judged: what a shaper leaves there is mostly the noise.
JUDGED_M_NONE = 0.15


def table(name, rows, seeds):
    quiet = [(seed, info) for seed, (_, info) in zip(seeds, rows) if info["M_none"] < JUDGED_M_NONE]
    kept = [(seed, row) for seed, row in zip(seeds, rows) if row[1]["M_none"] >= JUDGED_M_NONE]
    seeds, rows = [seed for seed, _ in kept], [row for _, row in kept]
    lines = [f"**{name}** ({len(rows)} moves judged; wins: the moves on which the mode's M is the lowest of the ten "
             "shapers and learners)", "",
             "| mode | median | 90th percentile | worst | wins |", "|---|---|---|---|---|"]
    wins = {m: 0 for m in FIXED + LEARNED}
    for ratio, info in rows:
        winner = min(FIXED + LEARNED, key=lambda m: info["M"][m])
        wins[winner] += 1
    for m in LEARNED[::-1] + FIXED:
        values = np.array([ratio[m] for ratio, _ in rows])
        lines.append(f"| {m} | {np.median(values):.2f} | {np.percentile(values, 90):.2f} | {values.max():.2f} | "
                     f"{wins[m]} |")
    edges = [0, 0.4, 0.6, 0.8, 1.0, 1.25, np.inf]
    labels = ["≤ 0.4", "0.4-0.6", "0.6-0.8", "0.8-1.0", "1.0-1.25", "> 1.25"]
    lines += ["", "| M / best fixed | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for m in LEARNED[::-1]:
        values = [ratio[m] for ratio, _ in rows]
        counts = [sum(1 for v in values if lo < v <= hi or (lo == 0 and v <= hi)) for lo, hi in zip(edges, edges[1:])]
        lines.append(f"| {m} | " + " | ".join(str(c) for c in counts) + " |")
    reach = [info for _, info in rows if min(info["M"][m] for m in FIXED) <= 0.3 * info["M_none"]]
    early = [seed for seed, (_, info) in zip(seeds, rows) if info["stopped_early"]]
    contradicted = [seed for seed, (_, info) in zip(seeds, rows) if info["stopped_early"] and info["last_off"] > 0.25]
    lines += ["", f"MLIST stopped before its last trial on {len(early)} moves, {len(contradicted)} of them just after a "
              f"trial measured more than 25 % off its prediction ({', '.join(map(str, contradicted)) or 'none'})."]
    lines += ["", f"MLIST ≤ 0.15 × M_none in {sum(1 for i in reach if i['mlist_over_none'] <= 0.15)} of the "
              f"{len(reach)} moves where a fixed shaper reaches ≤ 0.3 × M_none; MLIST's worst trial over its first: "
              f"at most {max(i['mlist_worst_over_first'] for _, i in rows):.2f} "
              f"({sum(1 for _, i in rows if i['mlist_worst_over_first'] > 1.5)} moves above 1.5); final over first "
              f"above 1.01 on {sum(1 for _, i in rows if i['mlist_final_over_first'] > 1.01)} moves"]
    if quiet:
        lines += ["", f"Not judged (M_none below {JUDGED_M_NONE} m/s): " + ", ".join(
            f"{seed} (M_none {info['M_none']:.3f}, MLIST / best fixed {info['M']['mlist'] / info['best']:.2f})"
            for seed, info in quiet)]
    return lines


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--launcher", default="build/release/deploy/quell-launch")
    p.add_argument("--mover", default="build/release/tests/bench/quell_random_move")
    p.add_argument("--tuning", default="1-40", type=seed_range)
    p.add_argument("--validation", default="1001-1040", type=seed_range)
    p.add_argument("--deployments", default="single", type=lambda s: s.split(","))
    p.add_argument("--trials", default=10, type=int)
    p.add_argument("--jobs", default=2, type=int)
    p.add_argument("--out", default="/tmp/quell-random-moves")
    p.add_argument("--table", help="also write the tables (markdown) to this file")
    p.add_argument("--reuse", action="store_true", help="the tables again from DIR/results.json, launching nothing")
    args = p.parse_args()
    if not set(args.deployments) <= {"single", "processes"} or not args.deployments:
        sys.exit("random_moves.py: --deployments is single, processes or single,processes")
    if not args.tuning and not args.validation:
        sys.exit("random_moves.py: --tuning and --validation are both empty: no move to run")
    if args.jobs < 1 or args.trials < 1:
        sys.exit("random_moves.py: --jobs and --trials are at least 1")
    os.makedirs(args.out, exist_ok=True)
    seeds = args.tuning + args.validation
    stored = os.path.join(args.out, "results.json")
    if args.reuse:
        try:
            with open(stored) as f:
                results = [r for r in json.load(f) if r["move"]["seed"] in seeds]
            if any(r.get("trials") != args.trials for r in results):
                sys.exit(f"random_moves.py: --reuse: {stored} was run with another --trials")
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"random_moves.py: --reuse: cannot read {stored}: {e}")
        if any(d not in r for r in results for d in args.deployments):
            sys.exit(f"random_moves.py: --reuse: {stored} holds no runs of every --deployments given")
        moves = [r["move"] for r in results]
    else:
        try:
            made = subprocess.run([args.mover, "--out", os.path.join(args.out, "moves")] + [str(s) for s in seeds],
                                  stdout=subprocess.PIPE, text=True, check=True)
        except (OSError, subprocess.CalledProcessError) as e:
            sys.exit(f"random_moves.py: {args.mover}: {e} (build it: cmake --build --preset release)")
        moves = [json.loads(line) for line in made.stdout.splitlines()]
        slots = queue.Queue()
        for slot in range(args.jobs):
            slots.put(slot)
        results, lock = [], threading.Lock()

        def one(move):
            r = run_move(args, move, slots)
            with lock:  # each move kept as it ends: an interrupted benchmark keeps what it ran
                results.append(r)
                with open(stored + ".tmp", "w") as f:
                    json.dump(results, f, indent=1)
                os.replace(stored + ".tmp", stored)
            return r

        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(one, moves))
        with open(stored, "w") as f:
            json.dump(results, f, indent=1)
    lines, failures = [], []
    for r in results:
        move = r["move"]
        for d in args.deployments:
            if r[d]["exit"] != 0:
                failures.append(f"move {move['seed']} ({d}): exit {r[d]['exit']}: {' / '.join(r[d]['stderr'])}")
        if len(args.deployments) == 2 and all(r[d]["summary"] for d in args.deployments):
            a, b = ([(x["index"], x["mode"], x["accel_sha256"]) for x in r[d]["summary"]["runs"]]
                    for d in args.deployments)
            if a != b:
                failures.append(f"move {move['seed']}: the deployments' digests differ")
    for name, set_seeds in (("Tuning set", args.tuning), ("Validation set", args.validation)):
        if not set_seeds:
            continue
        done = [r for r in results if r["move"]["seed"] in set_seeds and r[args.deployments[0]]["summary"]]
        rows = [ratios(r[args.deployments[0]]["summary"], args.trials) for r in done]
        if rows:
            lines += table(f"{name}, generator seeds {set_seeds[0]}-{set_seeds[-1]}", rows,
                           [r["move"]["seed"] for r in done]) + [""]
    runs = sum(len(r[d]["summary"]["runs"]) for r in results for d in args.deployments if r[d]["summary"])
    lines.append(f"{len(moves)} moves, {len(args.deployments)} deployment(s) ({', '.join(args.deployments)}): "
                 f"{sum(1 for r in results for d in args.deployments if r[d]['exit'] == 0)} launches ended with exit 0, "
                 f"{runs} runs" + ("; every run's digest equal in both" if len(args.deployments) == 2 and not any(
                     'differ' in x for x in failures) else ""))
    lines += failures
    text = "\n".join(lines)
    print(text)
    if args.table:
        with open(args.table, "w") as f:
            f.write(text + "\n")
    per_move = os.path.join(args.out, "moves.md")
    with open(per_move, "w") as f:
        f.write("| seed | segments | moving | s | kg | M_none | best fixed | list / best | mlist / best | trials |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for r in results:
            m, s = r["move"], r[args.deployments[0]]["summary"]
            if not s:
                continue
            ratio, info = ratios(s, args.trials)
            f.write(f"| {m['seed']} | {m['segments']} | {m['moving']} | {m['duration_s']:.2f} | {m['payload_kg']} | "
                    f"{info['M_none']:.3f} | {info['best']:.3f} ({info['best_mode']}) | {ratio['list']:.2f} | "
                    f"{ratio['mlist']:.2f} | {info['mlist_trials']} |\n")
    print(f"(per move: {per_move})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
