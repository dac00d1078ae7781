"""One single-process quell-launch for a study script (tests/bench/mlist_*.py): the launch's
folder is the study's own, replaced at every run of it."""
import json
import os
import shutil
import subprocess


def launch_single(launcher, out, args):
    """Launches `args` (trajectory, payload, seed, modes, ...) in one process into `out`; returns
    its summary.json. A failed launch raises RuntimeError naming the command, its exit code and
    the end of its stderr."""
    shutil.rmtree(out, ignore_errors=True)
    cmd = [launcher, "--deployment", "single", *args, "--out", out, "--no-plots", "--overwrite"]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {done.returncode}: {done.stderr.strip()[-400:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)
