#!/usr/bin/python3
"""A soak bench (not a test): ROBOTS robots, each a five-process launch, on one DDS domain for
MINUTES minutes, then stopped with Ctrl-C's signal. It checks that every run each robot completed
has the digest that robot's launch gives alone in one process, and it prints every process's RSS
over the soak: at the first tenth, at the end, and the peak (VmHWM).

  tests/bench/soak.py [--robots 8] [--minutes 30] [--build build/release]

Each robot runs LIST with no convergence test ([list] improvement = 0: it runs its whole budget
of 1000 trials) on trajectory 1 with the default 1.5 s window; a robot whose launch ends before
the soak starts the same launch again. The reference for robot R is the same launch in one
process (--deployment single), stopped once it has as many runs as the longest of the soak's. Every participant runs in a private network namespace (the
script re-executes itself under `unshare -n` with only lo up) on deploy/cyclonedds-loopback.xml.
Figures are of this machine and this run: docs/performance.md "Soak".
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench  # noqa: E402  (the shared helpers: the launch file, the RSS watch)

RUN_PREFIX = "run "
ARGS = ["--trajectory", "1", "--mode", "none,list", "--trials", "1000"]
EXTRA = "[list]\nimprovement = 0\n"


def digests(out):
    with open(os.path.join(out, "summary.json")) as f:
        return [r["accel_sha256"] for r in json.load(f)["runs"]]


def start(launch, out, robot, domain, deployment, env):
    config = out + ".toml"
    bench.write_config(config, domain, residual_window_s=1.5, robot=robot, stall_timeout_ms=10000, extra=EXTRA)
    log = open(out + ".log", "w")
    p = subprocess.Popen([launch, "--config", config, "--out", out, "--deployment", deployment] + ARGS,
                         stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    return p, log


def runs_logged(out):
    try:
        with open(out + ".log") as f:
            return sum(1 for line in f if line.startswith(RUN_PREFIX))
    except OSError:
        return 0


def stop(p, log, timeout_s=60):
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the launcher's group
    code = p.wait(timeout=timeout_s)
    log.close()
    return code


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robots", type=int, default=8)
    ap.add_argument("--minutes", type=float, default=30)
    ap.add_argument("--build", default=os.path.join(bench.ROOT, "build", "release"))
    a = ap.parse_args()
    if not bench.in_private_network():
        os.execvpe("unshare", ["unshare", "-n", sys.executable, *sys.argv], dict(os.environ, QUELL_BENCH_NETNS="1"))
    launch = os.path.join(os.path.abspath(a.build), "deploy", "quell-launch")
    os.environ["CYCLONEDDS_URI"] = "file://" + os.path.join(bench.DEPLOY, "cyclonedds-loopback.xml")
    env = dict(os.environ, QUELL_DDS_TAG=f"quell-soak-{os.getpid()}")  # one discovery for every robot
    work = tempfile.mkdtemp(prefix="quell-soak-")
    print(f"soak: {a.robots} robots x 5 processes on one domain for {a.minutes:g} min ({work})", flush=True)

    # Per robot, its launches in turn: (out, process, log, RSS watch).
    segments = [[] for _ in range(a.robots)]

    def begin(r):
        out = os.path.join(work, f"robot-{r}-{len(segments[r])}")
        p, log = start(launch, out, r, 23, "processes", env)
        segments[r].append((out, p, log, bench.RssWatch(p.pid)))

    for r in range(a.robots):
        begin(r)
    deadline = time.monotonic() + 60 * a.minutes
    while time.monotonic() < deadline:
        for r in range(a.robots):
            out, p, log, watch = segments[r][-1]
            if p.poll() is None:
                continue
            log.close()
            watch.finish()
            if p.returncode != 0:
                sys.exit(f"soak: robot {r}'s launch failed ({p.returncode}): see {out}.log")
            begin(r)  # finished before the soak: the same launch again
        time.sleep(1)
    for r in range(a.robots):
        out, p, log, watch = segments[r][-1]
        code = stop(p, log)
        watch.finish()
        if code not in (0, 130):  # 0: it finished just before the stop
            sys.exit(f"soak: robot {r}'s launch ended with {code} when stopped (130 expected): see {out}.log")

    # Each robot alone in one process, to as many runs as its longest launch of the soak.
    equal, total = True, 0
    for r in range(a.robots):
        soaked = [digests(out) for out, _, _, _ in segments[r]]
        total += sum(len(d) for d in soaked)
        out = os.path.join(work, f"alone-{r}")
        p, log = start(launch, out, r, 24, "single", env)
        longest = max(len(d) for d in soaked)
        while runs_logged(out) < longest and p.poll() is None:
            time.sleep(0.2)
        stop(p, log)
        alone = digests(out)
        same = all(alone[:len(d)] == d for d in soaked)
        equal = equal and same
        print(f"robot {r}: {len(soaked)} launch(es), {sum(len(d) for d in soaked)} runs, every digest as alone: "
              f"{'yes' if same else 'NO'}", flush=True)
    watches = [w for seg in segments for _, _, _, w in seg]

    print("\nRSS per process over the soak [MB]: at the first tenth, at the end, the peak (VmHWM)")
    print("  %-16s %7s %9s %9s %9s" % ("process", "count", "tenth", "end", "peak"))
    by_name = {}
    for w in watches:
        for name, series in w.rss_kb.items():
            by_name.setdefault(name, []).append((series[min(len(series) - 1, len(series) // 10)], series[-1],
                                                 w.peak_kb.get(name, 0)))
    for name, rows in sorted(by_name.items()):
        # The median over the robots of each figure, and the largest growth.
        tenth = statistics.median(x[0] for x in rows) / 1024
        end = statistics.median(x[1] for x in rows) / 1024
        peak = max(x[2] for x in rows) / 1024
        grow = max(x[1] - x[0] for x in rows) / 1024
        print("  %-16s %7d %9.1f %9.1f %9.1f   largest growth %+.2f" % (name, len(rows), tenth, end, peak, grow))
    print(f"\n{total} runs in all; every robot's digests as alone: {'yes' if equal else 'NO'}")
    sys.exit(0 if equal else 1)


if __name__ == "__main__":
    main()
