#!/usr/bin/python3
"""Does shaping the swing and the arm apart change what MLIST's shared FIR leaves? A study, not a
test (CI does not run it). Takes MLIST's first trial's FIR from a launch (a `--mode none,mlist`
launch of the same trajectory and payload) and runs variants of it per axis on the plant through
quell_trial_server (one noise realisation, so M depends on the shapers alone). Last, within the
delay of that FIR (D, its last impulse): the fit made again to D - d from the server's baseline
(MLIST's trial-1 rule: the lowest predicted M of the delayed copies, scipy's SLSQP), with the
swing's impulses d later than the arm's.
  tests/bench/per_axis_probe.py DIR --trajectory 2 --payload 100
"""
import argparse
import json
import os
import subprocess
import tempfile

import numpy as np
from scipy.optimize import minimize
from scipy.signal import butter, filtfilt

SERVER = os.path.join(os.path.dirname(__file__), "..", "..", "build", "release", "tests", "bench", "quell_trial_server")


def fit_fir(g, i0, i1, dt, duration, spacing=0.005):
    """MLIST's first trial: a >= 0, sum 1, taps every `spacing` up to `duration`, minimising the
    window's integral of the norm of sum_k a_k g(t - k spacing) (the norm smoothed as MLIST does)."""
    step = int(round(spacing / dt))
    taps = int(np.floor(duration / spacing + 1e-9)) + 1
    n = np.arange(i0, i1 + 1)
    copies = np.stack([g[np.clip(n - k * step, 0, None)] for k in range(taps)], 0)
    eps = 1e-3 * np.linalg.norm(g[i0:i1 + 1], axis=1).mean()

    def f(a):
        y = np.tensordot(a, copies, 1)
        norm = np.sqrt((y * y).sum(1) + eps * eps)
        return norm.sum() * dt, np.tensordot(copies, y / norm[:, None], ([1, 2], [0, 1])) * dt

    res = minimize(f, np.full(taps, 1.0 / taps), jac=True, method="SLSQP", bounds=[(0, 1)] * taps,
                   constraints=[{"type": "eq", "fun": lambda a: a.sum() - 1, "jac": lambda a: np.ones_like(a)}],
                   options={"maxiter": 500, "ftol": 1e-10})
    a = np.where(res.x > 1e-6, res.x, 0)
    a /= a.sum()
    keep = a > 0
    return list(a[keep]), list((np.arange(taps) * spacing)[keep])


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
    info = json.loads(server.stdout.readline())
    M_none = info["M_none"]

    def run(name, swing, arm, csv=None):
        req = {"A": [swing[0], arm[0], arm[0]], "T": [swing[1], arm[1], arm[1]]}
        if csv:
            req["csv"] = csv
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
    for d in (0.01, 0.02, 0.04, 0.06, 0.08):
        run("swing delayed %.0f ms" % (d * 1e3), (A, [t + d for t in T]), fir)
        run("arm delayed %.0f ms" % (d * 1e3), fir, (A, [t + d for t in T]))
    # Within the FIR's delay D: refitted to D - d, the swing d later.
    dt = 1e-3
    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "baseline.csv")
        run("baseline again (none)", none, none, csv)
        raw = np.loadtxt(csv, delimiter=",", skiprows=1)[:, 1:]
    band = butter(2, [2, 30], "bandpass", fs=1 / dt)
    g = filtfilt(*band, raw - raw.mean(0), axis=0)
    i0 = int(round(info["t_i"] / dt))
    i1 = i0 + int(round(info["window"] / dt))
    D = max(T)
    for d in (0.0, 0.02, 0.04, 0.06):
        a, t = fit_fir(g, i0, i1, dt, D - d)
        run("fit to D - %.0f ms, swing %.0f ms later" % (d * 1e3, d * 1e3), (a, [x + d for x in t]), (a, t))
    server.stdin.close()
    server.wait()


if __name__ == "__main__":
    main()
