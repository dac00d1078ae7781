"""quell-report DIR [DIR...] (deploy/report in the repository): draws a launch's report from its
outputs (summary.json, runs/*.csv); given several, also launches.md and fig-launches.png, comparing them, in the working directory.

Writes into DIR (quell-launch calls it after every launch; run it again to redraw):
  fig-compare.png        none / IST / TVIST / LIST's / MLIST's final trial, residual vibration (paper Figs. 8, 11, 13)
  fig-window.png         the residual window alone (t_i to t_f): every mode's final run, log scale
  fig-list-trials.png    the residual vibration of every LIST trial (Fig. 9)
  fig-list-parameters.png  LIST's learned A1 and T2 per trial and axis
  fig-m-per-trial.png    M per LIST and MLIST trial (and MLIST's prediction) against M_none, M_IST, M_TVIST
                         and the best fixed shaper (Figs. 10, 12)
  fig-spectrum.png       the baseline's residual spectrum and each mode's final run's, with each shaper's
                         residual-vibration curve V(f) over it, as input-shaping calibration tools draw it
  fig-mlist-shaper.png   MLIST's learned FIR, trial by trial (when MLIST ran)
  fig-delay.png          M against the delay each mode's shaper adds, a point per mode, and MLIST's budget
  report.md              the result table, every run, and the plots
Exit codes: 0 drawn, 2 DIR is not a launch's output or a quell-learn state (named), 1 drawing
failed. An unfinished launch or learning is drawn, and says so.

Debian's python3 (python3-matplotlib, python3-scipy): it is /usr/bin/python3, not one on PATH.
A Ctrl-C (or SIGTERM) stops it with exit 130 and one line: the figures drawn so far are kept,
report.md is written last.
"""
import os
import signal
import sys


class Stopped(BaseException):
    """A SIGINT or SIGTERM: the report stops where it is. Not an Exception: no library's broad
    `except Exception` swallows it."""


def stop(signal_number, _frame):
    # One stop: a second signal (the terminal's Ctrl-C and the launcher's, forwarded) is ignored.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise Stopped(signal.Signals(signal_number).name)


signal.signal(signal.SIGINT, stop)  # before anything slow is imported
signal.signal(signal.SIGTERM, stop)

from figures import (plot_compare, plot_delay, plot_list_parameters, plot_list_trials, plot_m_per_trial,
                     plot_mlist_shapers, plot_spectrum, plot_window)
from markdown import compare_launches, write_markdown
import outputs
from outputs import BadOutput, csv_path, finished, is_state, load_samples, load_summary, residual_vibration

# Run as quell-report (installed) or deploy/report (the repository), each a launcher that names it.
NAME = os.environ.get("QUELL_REPORT_NAME", "quell-report")
USAGE = (f"usage: {NAME} DIR [DIR...]   (DIR: a launch's output folder, with summary.json and runs/;\n"
         "several: each one's report, and launches.md with fig-launches.png comparing them in the working directory)\n"
         f"       {NAME} --version")


def draw(out_dir):
    summary = load_summary(out_dir)
    outputs.stamp = None if finished(summary) else (
        f"UNFINISHED LEARNING: {len(summary['runs'])} recordings so far" if is_state(summary) else
        f"UNFINISHED LAUNCH: {len(summary['runs'])} runs so far (quell-launch --resume {out_dir} continues it)")
    dt = summary["config"]["dt_s"]
    cache = {}

    def signals(run):
        if run["index"] not in cache:
            t, raw = load_samples(out_dir, run)
            cache[run["index"]] = (t, residual_vibration(raw, dt))
        return cache[run["index"]]

    for run in summary["runs"]:  # every CSV is there before anything is drawn
        if not os.path.isfile(csv_path(out_dir, run)):
            raise BadOutput(f"{csv_path(out_dir, run)} is missing (summary.json lists run {run['index']})")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise RuntimeError(f"matplotlib is missing ({e}): apt-get install python3-matplotlib") from e
    figures = [plot_compare(plt, out_dir, summary, dt, signals), plot_window(plt, out_dir, summary, signals),
               plot_list_trials(plt, out_dir, summary, signals), plot_list_parameters(plt, out_dir, summary),
               plot_m_per_trial(plt, out_dir, summary), plot_spectrum(plt, out_dir, summary, signals),
               plot_mlist_shapers(plt, out_dir, summary), plot_delay(plt, out_dir, summary)]
    figures = [f for f in figures if f]
    write_markdown(out_dir, summary, figures)
    return figures


def version_text():
    """As every command's --version: the quell-launch of the same build or install answers it
    (its launcher names it in QUELL_LAUNCH), so that the report's text is the build's."""
    import subprocess
    launch = os.environ.get("QUELL_LAUNCH", "")
    try:
        text = subprocess.run([launch, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return f"{os.path.basename(NAME)} ? (no quell-launch beside it: run it as quell-report or deploy/report)"
    return "quell-report" + text[len("quell-launch"):] if text.startswith("quell-launch") else text


def main(argv):
    if len(argv) == 2 and argv[1] == "--version":
        print(version_text())
        return 0
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(USAGE, file=sys.stderr if len(argv) < 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    dirs = argv[1:]
    try:
        for d in dirs:  # every folder a launch's before anything is drawn
            load_summary(d)
        for d in dirs:
            figures = draw(d)
            print(f"report: {os.path.join(d, 'report.md')} ({', '.join(figures)})")
        if len(dirs) > 1:
            outputs.stamp = None  # the comparison's own figure: no folder's stamp
            print(f"compared: {compare_launches(dirs, os.getcwd())} (fig-launches.png)")
    except Stopped as e:
        print(f"{NAME}: stopped by {e}: the figures drawn so far are kept ({NAME} {' '.join(dirs)} draws them all)",
              file=sys.stderr)
        return 130
    except BadOutput as e:
        print(f"{NAME}: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # a drawing failure: say what, keep the outputs as they are
        print(f"{NAME}: drawing failed: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
