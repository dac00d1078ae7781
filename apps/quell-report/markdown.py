"""report.md for one launch, and launches.md with fig-launches.png comparing several."""
import os

from outputs import AXES, added_delay_s, final_run, finished, is_state, load_summary, save, unfinished_text, write_atomically


def write_text(path, text):
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)

    write_atomically(path, write)


def decision_table(out_dir, summary):
    """What to choose: each mode's final run (the baseline first) with its M, M over M_none, the
    vibration it takes away, the delay its shaper adds and its trials; then the recommended
    shaper and where shaper.toml holds it. The launch's own closing table, in Markdown."""
    runs, result = summary["runs"], summary["result"]
    M_none = runs[0]["M"]
    lines = ["## Decision", "", "| mode | M [m/s] | × M_none | less vibration | added delay | trials |",
             "|---|---|---|---|---|---|"]
    for mode in dict.fromkeys(r["mode"] for r in runs):
        run = final_run(summary, mode)
        trials = sum(r["mode"] == mode for r in runs)
        delay = added_delay_s(run)
        less = "–" if mode == "none" else f"{100 * (1 - run['M'] / M_none):.1f} %"
        delay_text = "varies" if delay is None else "–" if mode == "none" else f"{1e3 * delay:.0f} ms"
        lines.append(f"| {mode} | {fmt(run['M'])} | {fmt(run['M'] / M_none, 3)} | {less} | {delay_text} | {trials} |")
    best = result.get("recommended")
    if best and is_state(summary) and not finished(summary):
        run = min((r for r in runs if r["mode"] == best), key=lambda r: r["M"])
        lines += ["", f"**Best so far**: recording {run['index']} ({best}), {100 * (1 - run['M'] / M_none):.1f} % less "
                      f"vibration than the unshaped one; the learning goes on with "
                      f"`{os.path.join(out_dir, 'next-shaper.toml')}`."]
    elif best:
        run = final_run(summary, best)
        lines += ["", f"**Recommended: {best}**, {100 * (1 - run['M'] / M_none):.1f} % less vibration than none for "
                      f"{1e3 * (added_delay_s(run) or 0):.0f} ms of added delay: its shaper is in "
                      f"`{os.path.join(out_dir, 'shaper.toml')}` (one `[thetaN]` table of impulse amplitudes and times "
                      "per axis, docs/architecture.md \"shaper.toml\")."]
    return lines + [""]


def fmt(value, digits=4):
    return "–" if value is None else f"{value:.{digits}f}"


def write_markdown(out_dir, summary, figures):
    c, result = summary["config"], summary["result"]
    M_none = result.get("M_none")
    if is_state(summary):
        what = "a machine of the user's (axes: the sensor's x, y, z)" if c.get("machine") else \
            "Quell's robot (axes: its joints)"
        intro = (f"quell-learn state: {len(summary['runs'])} recordings of {what}, {c['modes'][0]}, at most "
                 f"{c['trials']} shaped recordings, sampled every {1e3 * c['dt_s']:g} ms.")
    else:
        intro = (f"Trajectory {c['trajectory']} ({c.get('trajectory_name', '')}), payload {c['payload_kg']:g} kg, seed "
                 f"{c['seed']}, deployment {c['deployment']}, control period {1e3 * c['dt_s']:g} ms.")
    lines = [
        "# Quell report",
        "",
        intro,
        "",
    ]
    if not finished(summary):
        lines += [unfinished_text(summary, out_dir), ""]
    lines += decision_table(out_dir, summary)
    lines += ["", "## Identified from the unshaped run", "", "| axis | f [Hz] | f_n [Hz] | ζ |", "|---|---|---|---|"]
    for axis, mode_id in zip(AXES, summary["identified"]):
        if mode_id:
            lines.append(f"| {axis} | {mode_id['frequency_hz']:.3f} | {mode_id['natural_hz']:.3f} | {mode_id['damping_ratio']:.4f} |")
        else:
            lines.append(f"| {axis} | – | – | – (does not move, or no clear mode) |")
    lines += ["", "## Runs", "", "| run | mode | M | M_axis θ1 θ2 θ3 | shapers (A1, T2 [ms], rule) | digest |",
              "|---|---|---|---|---|---|"]
    for run in summary["runs"]:
        parts = []
        for i, axis in enumerate(AXES):
            s = run["shaper"][axis]
            if s["type"] == "none":
                continue
            text = f"{axis} {s['type']}"
            if s["type"] == "mlist" or len(s["A"]) > 2:
                text += f" {len(s['A'])} impulses over {1e3 * s['T'][-1]:.1f} ms"
                if s["type"] == "mlist" and run.get("mlist") and \
                        i == next(j for j, a in enumerate(AXES) if run["shaper"][a]["type"] == "mlist"):
                    text += f", {run['mlist']['step']}, predicted M {run['mlist']['predicted_M']:.4f}"
            elif len(s["A"]) == 2 and len(s["T"]) == 2:
                text += f" {s['A'][0]:.3f}, {1e3 * s['T'][1]:.1f}"
            if run.get("rule"):
                text += f", {run['rule'][i]}"
                if (run.get("clipped") or [False] * 3)[i]:
                    text += " (clipped)"  # as the launcher's run lines say
            parts.append(text)
        m_axis = " ".join(f"{v:.3f}" for v in run["M_axis"])
        lines.append(f"| {run['index']} | {run['mode']} | {run['M']:.4f} | {m_axis} | {'; '.join(parts) or '–'} | "
                     f"`{run['accel_sha256'][:16]}` |")
    lines += ["", "## Plots", ""]
    captions = {
        "fig-compare.png": "Residual vibration of each mode (the paper's Figs. 8, 11, 13).",
        "fig-window.png": "The residual window alone: every mode's final run, log scale.",
        "fig-list-trials.png": "LIST's residual vibration trial by trial (Fig. 9).",
        "fig-list-parameters.png": "LIST's learned A1 and T2 per trial.",
        "fig-m-per-trial.png": "M per LIST trial (Figs. 10, 12).",
        "fig-spectrum.png": "Residual spectrum of the baseline and of each mode's final run, and the shapers' "
                            "residual-vibration curves.",
        "fig-mlist-shaper.png": "MLIST's learned FIR shaper, trial by trial.",
        "fig-delay.png": "M against the delay each mode's shaper adds, and MLIST's delay budget.",
    }
    for name in figures:
        lines += [f"![{captions[name]}]({name})", "", captions[name], ""]
    write_text(os.path.join(out_dir, "report.md"), "\n".join(lines) + "\n")


def compare_launches(dirs, where):
    """Several launches side by side: launches.md (each launch's M per mode, and / M_none) and
    fig-launches.png (M / M_none per mode, one bar per launch), written into `where`."""
    summaries = [load_summary(d) for d in dirs]
    modes = list(dict.fromkeys(r["mode"] for s in summaries for r in s["runs"]))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def label(s, d):
        c = s["config"]
        name = os.path.basename(os.path.normpath(d))
        if is_state(s):
            return f"{name}: quell-learn state, {c['modes'][0]}, {len(s['runs'])} recordings"
        return f"{name}: trajectory {c['trajectory']}, {c['payload_kg']:g} kg, seed {c['seed']}"

    rows = ["# Quell: launches compared", "", "M [m/s] of each mode's final run (and M / M_none).", "",
            "| launch | " + " | ".join(modes) + " |", "|---|" + "---|" * len(modes)]
    ratios = []
    for s, d in zip(summaries, dirs):
        M_none = s["runs"][0]["M"]
        cells, line = [], []
        for m in modes:
            run = final_run(s, m)
            cells.append(f"{run['M']:.4f} ({run['M'] / M_none:.3f})" if run else "")
            line.append(run["M"] / M_none if run else float("nan"))
        rows.append(f"| {label(s, d)} | " + " | ".join(cells) + " |")
        ratios.append(line)
    rows += ["", "![M / M_none per mode and launch](fig-launches.png)", ""]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(modes) + 2), 3.8))
    width = 0.8 / len(summaries)
    for k, (s, d, line) in enumerate(zip(summaries, dirs, ratios)):
        ax.bar([i + (k - (len(summaries) - 1) / 2) * width for i in range(len(modes))], line, width, label=label(s, d))
    ax.set_xticks(range(len(modes)), modes)
    ax.set_ylabel("M / M_none")
    ax.legend(fontsize=7)
    ax.set_title("Each mode's final run, launch by launch", fontsize=10)
    fig.tight_layout()
    save(plt, fig, where, "fig-launches.png")
    write_text(os.path.join(where, "launches.md"), "\n".join(rows) + "\n")
    return os.path.join(where, "launches.md")
