#!/usr/bin/python3
"""How well does the baseline predict MLIST's trials? A study, not a test (CI does not run it).
Reads one launch's outputs (a `--mode none,mlist` launch, or any launch with both) and prints:
  1. per MLIST trial: M measured, M predicted from the baseline alone (the delayed copies of
     its nu, eq. 18 over the window), and M of the error, in the window's part while the shaped
     motion still ends (t_i to t_i + D) and after it;
  2. where the first trial's error sits in frequency;
  3. per pair of trials (each against the best before it): how much of the measured difference
     the baseline's copies predict, and how much a gain and phase per frequency band fitted
     freely to every earlier pair explains (an LTI correction of g: if it cannot, the change is
     not a filter of the baseline's response).
  tests/bench/mlist_prediction.py DIR [--bands 11]
nu is recomputed from runs/*.csv as measures.hpp defines it (mean removed, Butterworth band-pass
2-30 Hz of order 2, forward and backward).
"""
import argparse
import json
import os

import numpy as np
from scipy.signal import butter, filtfilt


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--bands", type=int, default=11)
    args = p.parse_args()
    with open(os.path.join(args.dir, "summary.json")) as f:
        summary = json.load(f)
    runs = [r for r in summary["runs"] if r["mode"] in ("none", "mlist")]
    if not runs or runs[0]["mode"] != "none" or len(runs) < 3:
        raise SystemExit("mlist_prediction.py: needs a launch with the baseline and two MLIST trials at least")
    dt = summary["config"]["dt_s"] if "config" in summary and "dt_s" in summary["config"] else 1e-3
    band = butter(2, [2, 30], "bandpass", fs=1 / dt)

    def nu(r):
        raw = np.loadtxt(os.path.join(args.dir, "runs", f"{r['index']:03d}-{r['mode']}.csv"), delimiter=",",
                         skiprows=1)[:, 1:]
        return filtfilt(*band, raw - raw.mean(0), axis=0)

    def fir(r):
        if r["mode"] == "none":
            return np.array([1.0]), np.array([0])
        s = next(a for a in r["shaper"].values() if a["type"] == "mlist")
        return np.array(s["A"]), np.round(np.array(s["T"]) / dt).astype(int)

    def shaped(r, g):
        y = np.zeros_like(g)
        for a, k in zip(*fir(r)):
            y[k:] += a * g[: len(g) - k]
        return y

    nus = [nu(r) for r in runs]
    g = nus[0]
    i0 = int(round(runs[0]["residual_start_s"] / dt))
    i1 = int(round((runs[0]["residual_start_s"] + runs[0]["residual_window_s"]) / dt))

    def M(e, a=i0, b=i1):
        return np.linalg.norm(e[a : b + 1], axis=1).sum() * dt

    print("1. trial: M measured / predicted / of the error; while the motion ends; after it")
    for r, m in zip(runs[1:], nus[1:]):
        pr = shaped(r, g)
        k = i0 + fir(r)[1].max()
        print(f"  {r['index']:3d}: {M(m):.4f} / {M(pr):.4f} / {M(m - pr):.4f};"
              f"  to t_i+D {M(m, i0, k):.4f} / {M(pr, i0, k):.4f} / {M(m - pr, i0, k):.4f};"
              f"  after {M(m, k, i1):.4f} / {M(pr, k, i1):.4f} / {M(m - pr, k, i1):.4f}")

    print("2. share of the first trial's error power over the window, by band [Hz]")
    e = (nus[1] - shaped(runs[1], g))[i0 : i1 + 1]
    power = (np.abs(np.fft.rfft(e * np.hanning(len(e))[:, None], axis=0)) ** 2).sum(1)
    f = np.fft.rfftfreq(len(e), dt)
    edges = [0, 2, 4, 5, 6.5, 8, 10.5, 14, 20, 30, 1 / (2 * dt)]
    print("  " + "  ".join(f"{a:g}-{b:g}: {power[(f >= a) & (f < b)].sum() / power.sum():.2f}"
                           for a, b in zip(edges, edges[1:])))

    # g split into log-spaced bands (a triangular partition of unity in log f) and the bands'
    # quadrature parts: g_kappa = sum_b Re(kappa_b) g_b + Im(kappa_b) H[g_b].
    n = len(g)
    fn = np.fft.rfftfreq(n, dt)
    lc = np.log(np.geomspace(2.2, 28, args.bands))
    lf = np.log(np.maximum(fn, 1e-9))
    G = np.fft.rfft(g, axis=0)
    basis = []
    for b in range(args.bands):
        w = np.ones_like(lf)
        if b > 0:
            w = np.where(lf < lc[b], np.clip((lf - lc[b - 1]) / (lc[b] - lc[b - 1]), 0, 1), w)
        if b + 1 < args.bands:
            w = np.where(lf >= lc[b], np.clip((lc[b + 1] - lf) / (lc[b + 1] - lc[b]), 0, 1), w)
        basis.append(np.fft.irfft(G * w[:, None], n=n, axis=0))
        basis.append(np.fft.irfft(-1j * G * w[:, None], n=n, axis=0))

    print("3. step from the best earlier trial: M of the measured difference / of the baseline's"
          " prediction's error / of the band-corrected prediction's error")
    Ms = [M(x) for x in nus]
    rows, rhs = [], []
    for k in range(2, len(runs)):
        best = int(np.argmin(Ms[:k]))
        # the pairs seen before trial k, each against the best of its time
        j = k - 1
        jb = int(np.argmin(Ms[:j])) if j > 0 else 0
        if j != jb:
            rows.append(np.stack([(shaped(runs[j], x) - shaped(runs[jb], x))[i0 : i1 + 1].ravel() for x in basis], 1))
            rhs.append((nus[j] - nus[jb])[i0 : i1 + 1].ravel())
        dm = nus[k] - nus[best]
        dp = shaped(runs[k], g) - shaped(runs[best], g)
        line = f"  {runs[k]['index']:3d} from {runs[best]['index']:3d}: {M(dm):.4f} / {M(dm - dp):.4f}"
        if rows:
            A, b = np.vstack(rows), np.concatenate(rhs)
            x0 = np.tile([1.0, 0.0], args.bands)
            reg = 1e-6 * np.linalg.norm(A) ** 2 / len(x0)
            x = np.linalg.solve(A.T @ A + reg * np.eye(len(x0)), A.T @ b + reg * x0)
            dk = sum(c * (shaped(runs[k], v) - shaped(runs[best], v)) for c, v in zip(x, basis))
            line += f" / {M(dm - dk):.4f}"
        print(line)


if __name__ == "__main__":
    main()
