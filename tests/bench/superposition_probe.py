#!/usr/bin/python3
"""Does the plant superpose delayed copies of a motion? A study, not a test (CI does not run it).
MLIST predicts a shaped run as sum_k a_k nu_0(t - k Delta), the delayed copies of the baseline's
residual; that holds for a linear (time-invariant) robot. Through quell_trial_server (one noise
realisation, so M depends on the shaper alone) this runs, per delay d: the whole motion delayed by
d (shift invariance: nu_0 delayed must come back), and the two-impulse mixes (1 - w) r(t) +
w r(t - d), and prints M of the mix, of its superposition prediction (1 - w) nu_0 + w nu_0(t - d),
of the prediction's error, and of the change the prediction makes from the baseline (w times the
copy's difference): an error of the size of that change means the copies predict nothing of it.
  tests/bench/superposition_probe.py --trajectory 2 --payload 100
"""
import argparse
import json
import os
import subprocess
import tempfile

import numpy as np
from scipy.signal import butter, filtfilt

SERVER = os.path.join(os.path.dirname(__file__), "..", "..", "build", "release", "tests", "bench", "quell_trial_server")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trajectory", default="2")
    p.add_argument("--payload", default="100")
    p.add_argument("--delays-ms", default="30,84,150,300")
    p.add_argument("--weights", default="0.1,0.5")
    p.add_argument("--server", default=SERVER)
    args = p.parse_args()
    dt = 1e-3
    band = butter(2, [2, 30], "bandpass", fs=1 / dt)
    server = subprocess.Popen([args.server, "--deployment", "single", "--trajectory", args.trajectory, "--payload",
                               args.payload], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    info = json.loads(server.stdout.readline())
    i0 = int(round(info["t_i"] / dt))
    i1 = i0 + int(round(info["window"] / dt))

    def M(e):
        return np.linalg.norm(e[i0:i1 + 1], axis=1).sum() * dt

    def shift(x, k):
        y = np.zeros_like(x)
        y[k:] = x[: len(x) - k]
        return y

    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "run.csv")

        def run(A, T):
            server.stdin.write(json.dumps({"A": [A] * 3, "T": [T] * 3, "csv": csv}) + "\n")
            server.stdin.flush()
            json.loads(server.stdout.readline())
            raw = np.loadtxt(csv, delimiter=",", skiprows=1)[:, 1:]
            return filtfilt(*band, raw - raw.mean(0), axis=0)

        v0 = run([1.0], [0.0])
        print(f"trajectory {args.trajectory}, {args.payload} kg: M_none {M(v0):.4f} m/s")
        print("delay [ms]  shift error | w    M mix  M predicted  M error  M change predicted")
        for d_ms in (float(x) for x in args.delays_ms.split(",")):
            k = int(round(d_ms * 1e-3 / dt))
            vk = run([1.0], [k * dt])
            first = f"{d_ms:10.0f}  {M(vk - shift(v0, k)):11.4f}"
            for w in (float(x) for x in args.weights.split(",")):
                vm = run([1 - w, w], [0.0, k * dt])
                lin = (1 - w) * v0 + w * shift(v0, k)
                print(f"{first} | {w:.2f} {M(vm):6.3f} {M(lin):12.3f} {M(vm - lin):8.3f} {M(lin - v0):19.3f}")
                first = " " * 23
    server.stdin.close()
    server.wait()


if __name__ == "__main__":
    main()
