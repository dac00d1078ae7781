#!/usr/bin/python3
"""Does shaping the swing and the arm apart change what MLIST's shared FIR leaves? A study, not a
test (CI does not run it). Takes MLIST's first trial's FIR from a launch (a `--mode none,mlist`
launch of the same trajectory and payload) and runs variants of it per axis on the plant through
quell_trial_server (one noise realisation, so M depends on the shapers alone):
  tests/bench/per_axis_probe.py DIR --trajectory 2 --payload 100
"""
import argparse
import json
import os
import subprocess

SERVER = os.path.join(os.path.dirname(__file__), "..", "..", "build", "release", "tests", "bench", "quell_trial_server")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--trajectory", default="2")
    p.add_argument("--payload", default="100")
    p.add_argument("--server", default=SERVER)
    args = p.parse_args()
    with open(os.path.join(args.dir, "summary.json")) as f:
        runs = json.load(f)["runs"]
    fit = next(r for r in runs if r["mode"] == "mlist")
    sh = next(a for a in fit["shaper"].values() if a["type"] == "mlist")
    A, T = sh["A"], sh["T"]
    server = subprocess.Popen([args.server, "--deployment", "single", "--trajectory", args.trajectory, "--payload",
                               args.payload], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    M_none = json.loads(server.stdout.readline())["M_none"]

    def run(name, swing, arm):
        req = {"A": [swing[0], arm[0], arm[0]], "T": [swing[1], arm[1], arm[1]]}
        server.stdin.write(json.dumps(req) + "\n")
        server.stdin.flush()
        r = json.loads(server.stdout.readline())
        print("%-34s M %.4f = %.3f x M_none   M_axis %s" % (name, r["M"], r["M"] / M_none,
                                                          " ".join("%.3f" % m for m in r["M_axis"])))

    fir = (A, T)
    none = ([1.0], [0.0])
    print("M_none %.4f (this noise realisation)" % M_none)
    run("fit on every axis", fir, fir)
    for s in (0.85, 0.7):
        run("arm's FIR times x %.2f" % s, fir, (A, [t * s for t in T]))
        run("swing's FIR times x %.2f" % s, (A, [t * s for t in T]), fir)
    run("arm not shaped", fir, none)
    run("swing not shaped", none, fir)
    for d in (0.01, 0.02, 0.04):
        run("swing delayed %.0f ms" % (d * 1e3), (A, [t + d for t in T]), fir)
        run("arm delayed %.0f ms" % (d * 1e3), fir, (A, [t + d for t in T]))
    server.stdin.close()
    server.wait()


if __name__ == "__main__":
    main()
