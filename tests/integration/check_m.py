#!/usr/bin/python3
"""Recomputes M (paper eq. 18) of every run of a launch from its CSV, independently of Quell's
C++ code (scipy's Butterworth design and filtfilt, numpy's trapezoidal rule), and compares it
with summary.json. Prints one line per run; exits 1 if any differs by more than 1 %."""
import csv
import json
import sys
from pathlib import Path

import numpy as np
from scipy import signal


def m_of(csv_path, t_i, t_f):
    rows = list(csv.DictReader(open(csv_path)))
    t = np.array([float(r["t"]) for r in rows])
    x = np.array([[float(r[k]) for k in ("ax", "ay", "az")] for r in rows])
    dt = t[1] - t[0]
    b, a = signal.butter(2, [2, 30], "bandpass", fs=1 / dt)
    nu = np.column_stack([signal.filtfilt(b, a, x[:, k] - x[:, k].mean()) for k in range(3)])
    norm = np.linalg.norm(nu, axis=1)
    inside = (t >= t_i - 1e-9) & (t <= t_f + 1e-9)
    return np.trapz(norm[inside], t[inside])


def main(out_dir):
    out = Path(out_dir)
    summary = json.load(open(out / "summary.json"))
    worst = 0.0
    for run in summary["runs"]:
        t_i = run["residual_start_s"]
        t_f = t_i + run["residual_window_s"]
        ours = run["M"]
        theirs = m_of(out / "runs" / f"{run['index']:03d}-{run['mode']}.csv", t_i, t_f)
        rel = abs(ours - theirs) / theirs
        worst = max(worst, rel)
        print(f"{run['index']:3d} {run['mode']:9s} M quell {ours:.6f}  scipy {theirs:.6f}  rel {rel:.2e}")
    print(f"worst relative difference {worst:.2e}")
    return 0 if worst <= 0.01 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
