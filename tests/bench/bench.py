#!/usr/bin/python3
"""Quell's performance figures in one run on one machine (issue #8), printed as tables.

Run by tests/bench/run (which builds the release preset first); every DDS participant runs
in a private network namespace (this script re-executes itself under `unshare -n` with only
lo up, and uses deploy/cyclonedds-loopback.xml).

  (a) round trip of Quell's DDS layer (quell_rtt_bench) and of `ddsperf ping`/`pong`, for a
      PlantState-sized sample, two processes on loopback (ddsperf prints half the round
      trip: doubled here, and checked against its ping rate);
  (b) the plant's integration per tick, alone: CVODE's share of the very trials (c) and (d)
      run, in one process without DDS (quell_chain_bench); and, for reference, on a small
      sinusoidal torque about a held pose (quell_plant_bench, BM_PlantTick);
  (c), (d) the cost per tick of the single-process and the five-process deployments: the
      wall time between a launch's first and last run lines over the ticks of the runs in
      between (start-up and the first run excluded);
  real-time factors (simulated seconds per wall second), d / (a + b), scaling with trial
  length and with robots sharing a domain, and the peak RSS of every process with its growth
  over a 100-trial launch.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.join(ROOT, "build", "release")
DEPLOY = os.path.join(ROOT, "deploy")
LAUNCH = os.path.join(BUILD, "deploy", "quell-launch")
RTT = os.path.join(BUILD, "tests", "bench", "quell_rtt_bench")
PLANT_BENCH = os.path.join(BUILD, "tests", "bench", "quell_plant_bench")
HOT_BENCH = os.path.join(BUILD, "tests", "bench", "quell_hot_paths_bench")
CHAIN_BENCH = os.path.join(BUILD, "tests", "bench", "quell_chain_bench")
DT_S = 1e-3
COMPONENTS = ("quell-plant", "quell-servo", "quell-shaper", "quell-accel", "quell-learner", "quell-launch")
RUN_LINE = re.compile(r"^run\s+(\d+)\s")


def in_private_network():
    if os.environ.get("QUELL_BENCH_NETNS") == "1":
        subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
        return True
    return False


def write_config(path, domain, residual_window_s=0.8, robot=0, stall_timeout_ms=1000, extra=""):
    with open(path, "w") as f:
        f.write(f"[run]\nresidual_window_s = {residual_window_s}\n[dds]\ndomain = {domain}\nrobot = {robot}\n"
                f"stall_timeout_ms = {stall_timeout_ms}\n"
                f"[files]\nplant = \"{DEPLOY}/plant.toml\"\nservo = \"{DEPLOY}/servo.toml\"\n"
                f"accel = \"{DEPLOY}/accel.toml\"\n[report]\nplots = false\n{extra}")


class RssWatch:
    """Samples VmHWM/VmRSS of every Quell process below `root_pid` until stopped."""

    def __init__(self, root_pid):
        self.root = root_pid
        self.peak_kb = {}      # name -> max VmHWM seen
        self.rss_kb = {}       # name -> list of VmRSS samples
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def descendants(self):
        out, todo = [], [self.root]
        while todo:
            pid = todo.pop()
            out.append(pid)
            try:
                with open(f"/proc/{pid}/task/{pid}/children") as f:
                    todo += [int(c) for c in f.read().split()]
            except OSError:
                pass
        return out

    def run(self):
        while not self.stop.is_set():
            for pid in self.descendants():
                try:
                    with open(f"/proc/{pid}/status") as f:
                        status = f.read()
                except OSError:
                    continue
                name = re.search(r"^Name:\s+(\S+)", status, re.M).group(1)
                if not any(name.startswith(c[:15]) for c in COMPONENTS):
                    continue
                hwm = re.search(r"^VmHWM:\s+(\d+)", status, re.M)
                rss = re.search(r"^VmRSS:\s+(\d+)", status, re.M)
                if hwm:
                    self.peak_kb[name] = max(self.peak_kb.get(name, 0), int(hwm.group(1)))
                if rss:
                    self.rss_kb.setdefault(name, []).append(int(rss.group(1)))
            time.sleep(0.05)

    def finish(self):
        self.stop.set()
        self.thread.join()


class LaunchFailed(Exception):
    pass


def launch(out, args, domain, env_extra=None, residual_window_s=0.8, robot=0, watch=False, stall_timeout_ms=1000,
           extra=""):
    """Runs quell-launch; returns the run lines' arrival times, the summary, the RSS watch."""
    config = out + ".toml"
    write_config(config, domain, residual_window_s, robot, stall_timeout_ms, extra)
    env = dict(os.environ, **(env_extra or {}))
    argv = [LAUNCH, "--config", config, "--out", out] + args
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    rss = RssWatch(p.pid) if watch else None
    times, log = [], []
    for line in p.stdout:
        log.append(line)
        if RUN_LINE.match(line):
            times.append(time.monotonic())
    code = p.wait()
    if rss:
        rss.finish()
    if code != 0:
        raise LaunchFailed(f"bench: {' '.join(argv)} failed ({code}):\n{''.join(log[-20:])}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return times, summary, rss


def ticks_of(out, summary):
    """Ticks of every run, from the rows of its CSV."""
    ticks = []
    for k, run in enumerate(summary["runs"]):
        path = os.path.join(out, "runs", f"{k:03d}-{run['mode']}.csv")
        with open(path) as f:
            ticks.append(sum(1 for _ in f) - 1)
    return ticks


def per_tick_us(times, ticks):
    """Wall time per tick of runs 1..N-1 (run 0 includes start-up) [us]."""
    if len(times) < 3:
        sys.exit("bench: a launch needs at least 3 runs to time its ticks")
    return (times[-1] - times[0]) / sum(ticks[1:len(times)]) * 1e6


def rtt_ours(domain, count, wake):
    """Ping woken by a waitset (the plant's way); pong by `wake` (waitset: the servo's)."""
    env = dict(os.environ)
    pong = subprocess.Popen([RTT, "pong", "--domain", str(domain), "--wake", wake], env=env)
    out = subprocess.run([RTT, "ping", "--domain", str(domain), "--count", str(count)], env=env,
                         capture_output=True, text=True, timeout=600)
    pong.wait(timeout=30)
    if out.returncode != 0:
        sys.exit("bench: quell_rtt_bench failed: " + out.stderr)
    return json.loads(out.stdout)


def rtt_ddsperf(domain, seconds, size, pong_wake):
    pong = subprocess.Popen(["ddsperf", "-i", str(domain), "-D", str(seconds + 3), "pong", pong_wake],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    out = subprocess.run(["ddsperf", "-i", str(domain), "-D", str(seconds), "ping", "size", str(size), "waitset"],
                         capture_output=True, text=True, timeout=seconds + 60)
    pong.wait(timeout=30)
    # Per-second lines: "... size 216 mean 91.9us min 20.7us 50% 33.9us 90% 73.9us 99% ... cnt 5441"
    medians, means, counts = [], [], []
    for line in out.stdout.splitlines():
        m = re.search(r"size \d+ mean ([\d.]+)us min [\d.]+us 50% ([\d.]+)us .* cnt (\d+)", line)
        if m:
            means.append(float(m.group(1)))
            medians.append(float(m.group(2)))
            counts.append(int(m.group(3)))
    if len(medians) < 2:
        sys.exit("bench: ddsperf printed no latency figures:\n" + out.stdout[-2000:])
    # The first second includes discovery and warm-up.
    medians, means, counts = medians[1:], means[1:], counts[1:]
    # ddsperf prints half the round trip (a one-way latency): double it. Its ping waits for
    # each pong, so 1 s / pings per second is the mean round trip too, a check of that reading.
    return {"p50_us": 2 * statistics.median(medians),
            "mean_us": 2 * sum(m * c for m, c in zip(means, counts)) / sum(counts),
            "period_us": 1e6 * len(counts) / sum(counts), "count": sum(counts)}


def google_benchmark(binary, extra=()):
    out = subprocess.run([binary, "--benchmark_format=json", *extra], capture_output=True, text=True, timeout=900)
    if out.returncode != 0:
        sys.exit(f"bench: {binary} failed: {out.stderr}")
    return {b["name"]: b for b in json.loads(out.stdout)["benchmarks"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", metavar="FILE", help="also write the figures to FILE")
    ap.add_argument("--quick", action="store_true", help="fewer round trips and shorter scaling (a smoke run)")
    args = ap.parse_args()
    if not in_private_network():
        os.execvpe("unshare", ["unshare", "-n", sys.executable, *sys.argv],
                   dict(os.environ, QUELL_BENCH_NETNS="1"))
    os.environ["CYCLONEDDS_URI"] = "file://" + os.path.join(DEPLOY, "cyclonedds-loopback.xml")
    os.environ["QUELL_DDS_TAG"] = f"quell-bench-{os.getpid()}"
    work = tempfile.mkdtemp(prefix="quell-bench-")
    count = 3000 if args.quick else 20000
    fig = {}
    try:
        # (a) round trips
        # As the lockstep runs: ping (the plant) and pong (the servo) both woken by waitsets;
        # and, for reference, pong answering from a listener in the receive thread, which the
        # servo gave up (a write there that meets back-pressure blocks the very thread that
        # must take the acknowledgements: docs/performance.md).
        ours = rtt_ours(11, count, "waitset")
        theirs = rtt_ddsperf(12, 3 if args.quick else 10, ours["sample_bytes"], "waitset")
        ours_l = rtt_ours(18, count, "listener")
        theirs_l = rtt_ddsperf(19, 3 if args.quick else 10, ours["sample_bytes"], "listener")
        fig["rtt_ours_us"], fig["rtt_ddsperf_us"] = ours["p50_us"], theirs["p50_us"]
        fig["rtt_ours_listener_us"], fig["rtt_ddsperf_listener_us"] = ours_l["p50_us"], theirs_l["p50_us"]
        # (c), (d) the deployments, on the same launch: trajectory 2, the fixed shapers and IST
        modes = ["--trajectory", "2", "--mode", "none,ist,tvist,zv,zvd,mzv,ei"]
        # (b) the plant alone: its integration on those very trials (the torques of the servo
        # on that launch), then on a held pose; and the other hot paths
        chain_config = os.path.join(work, "chain.toml")
        write_config(chain_config, 0)
        chain = subprocess.run([CHAIN_BENCH, "--config", chain_config] + modes, capture_output=True, text=True,
                               timeout=600)
        if chain.returncode != 0:
            sys.exit("bench: quell_chain_bench failed: " + chain.stderr)
        chain = json.loads(chain.stdout)
        fig["plant_tick_us"] = chain["plant_tick_us"]
        fig["chain_tick_us"] = chain["chain_tick_us"]
        plant = google_benchmark(PLANT_BENCH, ["--benchmark_filter=BM_PlantTick/8$"])
        fig["plant_tick_hold_us"] = plant["BM_PlantTick/8"]["real_time"] / 1e3  # ns -> us
        hot = google_benchmark(HOT_BENCH)
        micro = google_benchmark(PLANT_BENCH, ["--benchmark_filter=RightHandSide|Jacobian"])
        times, summary, _ = launch(os.path.join(work, "single"), modes + ["--deployment", "single"], 13)
        fig["single_tick_us"] = per_tick_us(times, ticks_of(os.path.join(work, "single"), summary))
        times, summary, rss = launch(os.path.join(work, "multi"), modes + ["--deployment", "processes"], 14,
                                     watch=True)
        fig["multi_tick_us"] = per_tick_us(times, ticks_of(os.path.join(work, "multi"), summary))
        fig["rtf_single"] = DT_S / (fig["single_tick_us"] * 1e-6)
        fig["rtf_multi"] = DT_S / (fig["multi_tick_us"] * 1e-6)
        fig["ratio_floor"] = fig["multi_tick_us"] / (fig["rtt_ours_us"] + fig["plant_tick_us"])
        # The plant and the servo now answer in their listeners: the round trip the lockstep
        # pays is nearer the listener pong's, a stricter floor.
        fig["ratio_floor_listener"] = fig["multi_tick_us"] / (fig["rtt_ours_listener_us"] + fig["plant_tick_us"])
        fig["rtt_ratio"] = fig["rtt_ours_us"] / fig["rtt_ddsperf_us"]
        # Memory over 100 trials (five processes): LIST that never calls itself converged
        # ([list] improvement = 0) runs its whole trial budget.
        long_out = os.path.join(work, "long")
        budget = 30 if args.quick else 97  # + none, and the final trial on the best parameters
        times_long, summary_long, rss_long = launch(
            long_out, ["--trajectory", "1", "--mode", "none,list", "--trials", str(budget), "--deployment", "processes"],
            15, watch=True, residual_window_s=0.4, extra="[list]\nimprovement = 0\n")
        peak = {n: max(rss.peak_kb.get(n, 0), rss_long.peak_kb.get(n, 0)) for n in set(rss.peak_kb) | set(rss_long.peak_kb)}
        fig["rss_max_mb"] = max(peak.values()) / 1024
        growth = {n: (v[-1] - v[min(len(v) - 1, len(v) // 10)]) / 1024 for n, v in rss_long.rss_kb.items() if v}
        # Scaling: trial length doubling (five processes), robots sharing a domain.
        lengths = [0.8, 1.6, 3.2] if args.quick else [0.8, 1.6, 3.2, 6.4]
        by_length = []
        for w in lengths:
            o = os.path.join(work, f"len-{w}")
            t, s, _ = launch(o, ["--trajectory", "1", "--mode", "none,ist,tvist", "--deployment", "processes"], 16,
                             residual_window_s=w)
            ticks = ticks_of(o, s)
            by_length.append((w, ticks[1], per_tick_us(t, ticks)))
        by_robots = []
        for n in ([1, 2, 4] if args.quick else [1, 2, 4, 8]):
            env = {"QUELL_DDS_TAG": f"quell-bench-robots-{os.getpid()}"}  # one discovery for all robots
            results, failures = [None] * n, []
            start = time.monotonic()

            def one(k):
                o = os.path.join(work, f"robots-{n}-{k}")
                try:
                    # 5 n processes on this machine's cores: a slow tick is not a stall here.
                    t, s, _ = launch(o, ["--trajectory", "1", "--mode", "none,ist,tvist", "--deployment", "processes"],
                                     17, env_extra=env, robot=k, stall_timeout_ms=10000)
                    results[k] = (t, ticks_of(o, s))
                except Exception as e:  # noqa: BLE001 - reported below, for every robot
                    failures.append(f"robot {k}: {e}")

            threads = [threading.Thread(target=one, args=(k,)) for k in range(n)]
            for th in threads:
                th.start()
            for th in threads:
                th.join()
            wall = time.monotonic() - start
            if failures:
                raise LaunchFailed("\n".join(failures))
            first = min(r[0][0] for r in results)
            last = max(r[0][-1] for r in results)
            ticks_after_first = sum(sum(r[1][1:]) for r in results)
            by_robots.append((n, ticks_after_first / (last - first), wall))
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print("\nQuell performance (one run, this machine: %d cores; 1 kHz control, noise on)\n" % os.cpu_count())
    print("%-52s %12s" % ("figure", "value"))
    rows = [
        ("(a) round trip, Quell's DDS layer, p50 [us]", fig["rtt_ours_us"]),
        ("(a) round trip, ddsperf ping/pong, p50 [us]", fig["rtt_ddsperf_us"]),
        ("    the same, pong in a listener: Quell [us]", fig["rtt_ours_listener_us"]),
        ("    the same, pong in a listener: ddsperf [us]", fig["rtt_ddsperf_listener_us"]),
        ("    ours / ddsperf (target <= 1.2)", fig["rtt_ratio"]),
        ("(b) plant integration per tick, alone [us]", fig["plant_tick_us"]),
        ("    the same on a held pose (BM_PlantTick/8) [us]", fig["plant_tick_hold_us"]),
        ("    the whole chain in one process, no DDS [us]", fig["chain_tick_us"]),
        ("(c) single-process deployment per tick [us]", fig["single_tick_us"]),
        ("(d) five-process deployment per tick [us]", fig["multi_tick_us"]),
        ("    real-time factor, single (target >= 50)", fig["rtf_single"]),
        ("    real-time factor, five processes (target >= 20)", fig["rtf_multi"]),
        ("    d / (a + b) (target <= 1.5)", fig["ratio_floor"]),
        ("    d / (a with the pong in a listener + b)", fig["ratio_floor_listener"]),
        ("peak RSS of any process [MB] (target <= 32)", fig["rss_max_mb"]),
    ]
    for name, value in rows:
        print("%-52s %12.2f" % (name, value))
    print("\nround trips: ours %d (mean %.1f us, p90 %.1f, p99 %.1f), ddsperf %d (mean %.1f us, twice its printed"
          " one-way latency; 1 s / pings per second = %.1f us); sample %d bytes"
          % (ours["count"], ours["mean_us"], ours["p90_us"], ours["p99_us"], theirs["count"], theirs["mean_us"],
             theirs["period_us"], ours["sample_bytes"]))
    print("\npeak RSS per process [MB] (VmHWM), and RSS growth from the first tenth to the end of a %d-run launch [MB]"
          % len(summary_long["runs"]))
    for name in sorted(peak):
        print("  %-16s %8.1f   %+7.2f" % (name, peak[name] / 1024, growth.get(name, 0.0)))
    print("\nper-tick cost as the trial grows (five processes, trajectory 1)")
    print("  %-22s %10s %14s" % ("residual window [s]", "ticks/run", "us per tick"))
    for w, ticks, us in by_length:
        print("  %-22.1f %10d %14.1f" % (w, ticks, us))
    print("\nrobots sharing one domain (five processes each, trajectory 1, none/ist/tvist)")
    print("  %-8s %22s %12s" % ("robots", "ticks per wall second", "wall [s]"))
    for n, rate, wall in by_robots:
        print("  %-8d %22.0f %12.1f" % (n, rate, wall))
    print("\nmicrobenchmarks [ns per call]")
    for name, b in list(micro.items()) + list(hot.items()) + list(plant.items()):
        to_ns = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        print("  %-40s %12.0f" % (name, b["real_time"] * to_ns))
    if args.json:
        fig.update({"rss_per_process_mb": {n: v / 1024 for n, v in peak.items()},
                    "rss_growth_mb": growth,
                    "scaling_length": [{"residual_window_s": w, "ticks": t, "tick_us": u} for w, t, u in by_length],
                    "scaling_robots": [{"robots": n, "ticks_per_s": r, "wall_s": w} for n, r, w in by_robots]})
        with open(args.json, "w") as f:
            json.dump(fig, f, indent=2)
        print(f"\nfigures written to {args.json}")


if __name__ == "__main__":
    try:
        main()
    except LaunchFailed as e:
        sys.exit(str(e))
