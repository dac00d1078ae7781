"""A launch's outputs as the report reads them (summary.json, runs/*.csv), and the measures it
draws from them: ν as the learner computes it, a shaper's V(f), a run's added delay."""
import csv
import json
import math
import os

AXES = ("theta1", "theta2", "theta3")


class BadOutput(Exception):
    """DIR does not hold what a finished launch writes."""


def load_summary(out_dir):
    path = os.path.join(out_dir, "summary.json")
    if not os.path.isfile(path):
        raise BadOutput(f"{out_dir} holds no summary.json: it is not a launch's output folder")
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise BadOutput(f"{path} cannot be read as JSON: {e}") from e
    for key in ("config", "runs", "result", "identified"):
        if key not in summary:
            raise BadOutput(f"{path} has no '{key}': not a summary.json that Quell wrote")
    if not summary["runs"]:
        raise BadOutput(f"{path} lists no runs")
    return summary


# What every figure of an unfinished launch carries (main.draw sets it per folder).
stamp = None


def shown_modes(summary):
    """The modes a comparison draws, in the launch's order: the baseline, IST and TVIST, the
    best fixed shaper, the user's (given) and every learned one (several trials); not every
    fixed shaper a launch ran, which the decision table lists."""
    counts = {}
    for r in summary["runs"]:
        counts[r["mode"]] = counts.get(r["mode"], 0) + 1
    best_fixed = summary["result"].get("best_fixed")
    keep = {"none", "ist", "tvist", "given", "list", "mlist", best_fixed}
    return [m for m in counts if m in keep or counts[m] > 1]


def finished(summary):
    """Every run of the launch is in (summary.json of an older Quell, without the key: taken as
    finished, as it was drawn only then)."""
    return summary["result"].get("finished", True)


def is_state(summary):
    """A quell-learn state's summary.json (recordings of a machine or of the robot), not a launch's."""
    return summary["config"].get("tool") == "quell-learn"


def unfinished_text(summary, out_dir):
    if is_state(summary):
        return (f"**Unfinished learning**: {len(summary['runs'])} recordings so far; record the move with "
                f"`{os.path.join(out_dir, 'next-shaper.toml')}` applied and give it to quell-learn (its last answer "
                "says how).")
    return (f"**Unfinished launch**: {len(summary['runs'])} runs so far, the rest not run (stopped or failed); "
            f"`quell-launch --resume {out_dir}` continues it.")


def csv_path(out_dir, run):
    return os.path.join(out_dir, "runs", f"{run['index']:03d}-{run['mode']}.csv")


def load_samples(out_dir, run):
    """t and the raw accelerometer samples (n×3) of one run."""
    import numpy as np

    path = csv_path(out_dir, run)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != ["t", "ax", "ay", "az"]:
                raise BadOutput(f"{path}: header is {header}, expected t,ax,ay,az")
            data = np.array([[float(x) for x in row] for row in rows])
    except OSError as e:
        raise BadOutput(f"{path} cannot be read: {e}") from e
    except ValueError as e:
        raise BadOutput(f"{path}: a row is not numbers: {e}") from e
    if data.ndim != 2 or data.shape[0] < 16 or data.shape[1] != 4:
        raise BadOutput(f"{path}: too few rows or not 4 columns")
    return data[:, 0], data[:, 1:]


def residual_vibration(samples, dt):
    """ν: the samples less their mean, 2nd-order Butterworth band-pass 2-30 Hz, forward and
    backward (docs/architecture.md "Measures"; the learner's own computation is in C++)."""
    from scipy import signal

    b, a = signal.butter(2, [2.0, 30.0], btype="bandpass", fs=1.0 / dt)
    centred = samples - samples.mean(axis=0)
    return signal.filtfilt(b, a, centred, axis=0)


def residual_curve(amplitudes, times, freq_hz, zeta):
    """V(f): the residual vibration a shaper leaves of a unit-step response's mode at f with
    damping ζ, relative to no shaping (Singer & Seering; V = 1 unshaped)."""
    import numpy as np

    w = 2 * math.pi * np.asarray(freq_hz)
    wd = w * math.sqrt(max(1 - zeta * zeta, 1e-12))
    t_last = times[-1]
    c = sum(A * np.exp(-zeta * w * (t_last - T)) * np.cos(wd * T) for A, T in zip(amplitudes, times))
    s = sum(A * np.exp(-zeta * w * (t_last - T)) * np.sin(wd * T) for A, T in zip(amplitudes, times))
    return np.hypot(c, s)


def list_runs(summary):
    return [r for r in summary["runs"] if r["mode"] == "list"]


def first_run(summary, mode):
    return next((r for r in summary["runs"] if r["mode"] == mode), None)


def final_run(summary, mode):
    runs = [r for r in summary["runs"] if r["mode"] == mode]
    return runs[-1] if runs else None


def window_of(run):
    return run["residual_start_s"], run["residual_start_s"] + run["residual_window_s"]


def norm_of(nu):
    import numpy as np

    return np.linalg.norm(nu, axis=1)


def added_delay_s(run):
    """The delay a run's shaper adds to the move: its latest impulse over the axes. None for TVIST,
    whose second impulse's time varies along the move (summary.json keeps its first only)."""
    if any(run["shaper"][a]["type"] == "tvist" for a in AXES):
        return None
    return max((run["shaper"][a]["T"][-1] for a in AXES if run["shaper"][a]["T"]), default=0.0)


def write_atomically(path, write):
    """`write(tmp)` writes path's content into tmp, which then replaces path: a report stopped
    or failing half-way leaves every file whole (the old one, or the new), never a part."""
    tmp = path + ".tmp"
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def save(plt, fig, out_dir, name):
    """A figure into out_dir/name, whole or not at all; an unfinished launch's says so."""
    if stamp:
        fig.text(0.5, 0.005, stamp, ha="center", va="bottom", fontsize=8, color="#b00000")
    try:
        write_atomically(os.path.join(out_dir, name), lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    finally:
        plt.close(fig)
