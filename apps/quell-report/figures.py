"""The report's figures, each drawn from summary.json and the runs' samples into one PNG in the
launch's folder; each returns its file name, or None when the launch has nothing for it."""
import math
import os

from outputs import AXES, added_delay_s, final_run, list_runs, norm_of, residual_curve, save, shown_modes, window_of

MODE_COLOURS = {"none": "#7f7f7f", "ist": "#1f77b4", "tvist": "#ff7f0e", "list": "#2ca02c", "mlist": "#d62728",
                "given": "#8c564b"}


def colour_of(plt, mode, k):
    return MODE_COLOURS.get(mode, plt.get_cmap("tab10")((k + 4) % 10))


def plot_compare(plt, out_dir, summary, dt, signals):
    """Figs. 8, 11, 13: each mode's residual vibration on one time axis."""
    shown = [(m, final_run(summary, m)) for m in shown_modes(summary)]
    fig, axes = plt.subplots(len(shown), 1, sharex=True, sharey=True, figsize=(8, 1.9 * len(shown) + 0.6))
    if len(shown) == 1:
        axes = [axes]
    for k, (ax, (mode, run)) in enumerate(zip(axes, shown)):
        t, nu = signals(run)
        start, end = window_of(run)
        ax.plot(t, norm_of(nu), color=colour_of(plt, mode, k), lw=0.8)
        ax.axvspan(start, end, color="#000000", alpha=0.06, lw=0)
        label = f"{mode.upper()} (final trial)" if sum(r["mode"] == mode for r in summary["runs"]) > 1 else mode.upper()
        if mode == summary["result"].get("best_fixed") and mode not in ("ist", "tvist"):
            label += " (the best fixed shaper)"
        ax.set_title(f"{label}: M = {run['M']:.3f} m/s", fontsize=9, loc="left")
        ax.set_ylabel("|ν| [m/s²]")
    axes[-1].set_xlabel("t [s]   (shaded: residual window t_i … t_f)")
    fig.suptitle("Residual vibration at the tip, band-passed 2-30 Hz", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-compare.png")
    return "fig-compare.png"


def plot_list_trials(plt, out_dir, summary, signals):
    """Fig. 9: the residual vibration of every LIST trial, one row each."""
    runs = list_runs(summary)
    if not runs:
        return None
    fig, axes = plt.subplots(len(runs), 1, sharex=True, sharey=True, figsize=(8, 0.95 * len(runs) + 1.0))
    if len(runs) == 1:
        axes = [axes]
    for k, (ax, run) in enumerate(zip(axes, runs), start=1):
        t, nu = signals(run)
        start, end = window_of(run)
        inside = (t >= start - 0.3) & (t <= end)
        ax.plot(t[inside], norm_of(nu)[inside], color=MODE_COLOURS["list"], lw=0.7)
        ax.axvline(start, color="#000000", lw=0.5, alpha=0.4)
        ax.text(0.995, 0.8, f"trial {k}: M = {run['M']:.3f}", transform=ax.transAxes, ha="right", fontsize=7)
        ax.tick_params(labelsize=7)
    axes[-1].set_xlabel("t [s]   (line: t_i)")
    axes[len(axes) // 2].set_ylabel("|ν| [m/s²]")
    fig.suptitle("LIST: residual vibration trial by trial", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-list-trials.png")
    return "fig-list-trials.png"


def plot_m_per_trial(plt, out_dir, summary):
    """Figs. 10, 12: M per LIST (and MLIST) trial, with the other modes' M for reference."""
    runs = list_runs(summary)
    mlist = [r for r in summary["runs"] if r["mode"] == "mlist"]
    if not runs and not mlist:
        return None
    fig, ax = plt.subplots(figsize=(8.2, 3.8))
    k = list(range(1, len(runs) + 1))
    if runs:
        ax.plot(k, [r["M"] for r in runs], "-o", color=MODE_COLOURS["list"], label="LIST", ms=4)
    if mlist:
        km = list(range(1, len(mlist) + 1))
        ax.plot(km, [r["M"] for r in mlist], "-s", color=MODE_COLOURS["mlist"], label="MLIST", ms=4)
        ax.plot(km, [r["mlist"]["predicted_M"] for r in mlist], ":", color=MODE_COLOURS["mlist"], lw=1,
                label="MLIST, predicted")
        k = km if len(km) > len(k) else k
    for r_k, run in zip(k, runs):
        rules = sorted({rule for rule, s in zip(run["rule"] or [], AXES) if rule not in ("none",)} - {"none"})
        ax.annotate(",".join(rules), (r_k, run["M"]), textcoords="offset points", xytext=(0, 6), ha="center",
                    fontsize=6, rotation=45)
    result = summary["result"]
    for key, mode in (("M_none", "none"), ("M_ist", "ist"), ("M_tvist", "tvist")):
        if result.get(key) is not None:
            ax.axhline(result[key], color=MODE_COLOURS[mode], ls="--", lw=1, label=f"{mode.upper()} {result[key]:.3f}")
    if result.get("M_best_fixed") is not None and result.get("best_fixed") not in ("ist", "tvist"):
        ax.axhline(result["M_best_fixed"], color="#9467bd", ls="--", lw=1,
                   label=f"best fixed ({result['best_fixed']}) {result['M_best_fixed']:.3f}")
    ax.set_xlabel("trial (the last runs the best trial's shaper)")
    ax.set_ylabel("M [m/s]")
    ax.set_xticks(k)
    ax.set_ylim(bottom=0)
    # Beside the axes: inside, it covered the rule labels of the later trials.
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax.set_title("M per learning trial", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-m-per-trial.png")
    return "fig-m-per-trial.png"


def plot_spectrum(plt, out_dir, summary, signals):
    """The baseline's residual spectrum per sensor axis, and V(f) of each run's shapers."""
    import numpy as np

    baseline = summary["runs"][0]
    t, nu = signals(baseline)
    start, end = window_of(baseline)
    inside = (t >= start) & (t <= end)
    dt = summary["config"]["dt_s"]
    segment = nu[inside] * np.hanning(int(inside.sum()))[:, None]
    n = max(4096, 1 << int(math.ceil(math.log2(len(segment)))))
    freq = np.fft.rfftfreq(n, dt)
    amplitude = np.abs(np.fft.rfft(segment, n=n, axis=0)) * 2 / inside.sum()
    shown = freq <= 20
    fig, ax = plt.subplots(figsize=(10.5, 4.4))
    for j, name in enumerate(("x", "y", "z")):
        ax.plot(freq[shown], amplitude[shown, j], lw=0.9, color=("#444444", "#888888", "#bbbbbb")[j],
                label=f"baseline ν_{name}")
    # Each shaped mode's measured result beside the baseline's: the residual spectrum of its final
    # run (every sensor axis together), on the same scale.
    shaped = [m for m in shown_modes(summary) if m != "none"]
    if shaped:
        amp_0 = np.linalg.norm(amplitude, axis=1)
        ax.plot(freq[shown], amp_0[shown], lw=1.0, ls="--", color="#222222", label="baseline |ν| (x, y, z together)")
    for k, mode in enumerate(shaped):
        t_m, nu_m = signals(final_run(summary, mode))
        inside_m = (t_m >= start) & (t_m <= end)
        seg = nu_m[inside_m] * np.hanning(int(inside_m.sum()))[:, None]
        amp_m = np.linalg.norm(np.abs(np.fft.rfft(seg, n=n, axis=0)) * 2 / inside_m.sum(), axis=1)
        ax.plot(freq[shown], amp_m[shown], lw=1.2 if mode in ("list", "mlist") else 0.8,
                color=MODE_COLOURS.get(mode, plt.get_cmap("tab10")(k % 10)), label=f"{mode} final run |ν|")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("residual amplitude [m/s²]")
    curves = ax.twinx()
    # The launch's own modes, in its order: a learned one (several trials) drawn solid, one run once dotted.
    launched = [m for m in shown_modes(summary) if m not in ("none", "tvist")]
    styles = {m: "-" if sum(r["mode"] == m for r in summary["runs"]) > 1 else ":" for m in launched}
    for mode in styles:
        run = final_run(summary, mode)
        if run is None:
            continue
        for i, axis in enumerate(AXES):
            shaper = run["shaper"][axis]
            if shaper["type"] in ("none", "tvist") or len(shaper["A"]) < 2:
                continue
            if shaper["type"] == "mlist":
                first = next(j for j, a in enumerate(AXES) if run["shaper"][a]["type"] == "mlist")
                if i != first and shaper == run["shaper"][AXES[first]]:
                    continue  # the same FIR on every moving axis: one curve (a standard trial's family differs per axis)
            mode_id = summary["identified"][i]
            zeta = mode_id["damping_ratio"] if mode_id else 0.0
            v = residual_curve(shaper["A"], shaper["T"], freq[shown], zeta)
            colour = MODE_COLOURS.get(mode, "#9467bd")
            curves.plot(freq[shown], v, styles[mode], color=colour, lw=1.1, alpha=0.6 + 0.13 * i,
                        label=f"V(f) {mode} {axis}")
    for i, mode_id in enumerate(summary["identified"]):
        if mode_id:
            ax.axvline(mode_id["frequency_hz"], color="#d62728", lw=0.6, alpha=0.6)
            ax.text(mode_id["frequency_hz"], ax.get_ylim()[1] * (0.95 - 0.07 * i), f" {AXES[i]} {mode_id['frequency_hz']:.2f} Hz",
                    fontsize=7, color="#d62728")
    curves.set_ylabel("V(f) = residual / unshaped")
    curves.set_ylim(0, 1.25)
    lines = ax.get_legend_handles_labels()
    more = curves.get_legend_handles_labels()
    # Beside the plot, not over the data, however many modes ran.
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=6, loc="upper left", bbox_to_anchor=(1.09, 1.0),
              borderaxespad=0)
    tvist = " (TVIST's T2 varies: none drawn)" if final_run(summary, "tvist") else ""
    ax.set_title("Residual spectrum of the baseline and of the compared modes' final runs; shapers' residual-\n"
                 "vibration curves" + tvist, fontsize=9)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-spectrum.png")
    return "fig-spectrum.png"


def plot_list_parameters(plt, out_dir, summary):
    """LIST's learned parameters trial by trial: A1 and T2 of every axis it shapes (Figs. 10, 12)."""
    runs = list_runs(summary)
    if not runs:
        return None
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 4.4))
    trials = list(range(1, len(runs) + 1))
    for i, axis in enumerate(AXES):
        a1 = [r["shaper"][axis]["A"][0] if r["shaper"][axis]["type"] == "list" else None for r in runs]
        t2 = [1e3 * r["shaper"][axis]["T"][1] if r["shaper"][axis]["type"] == "list" else None for r in runs]
        if all(v is None for v in a1):
            continue
        colour, style = ("#1f77b4", "#2ca02c", "#d62728")[i], ("o-", "s--", "^:")[i]  # the arm's two often coincide
        top.plot(trials, a1, style, color=colour, lw=1.0, ms=3, label=axis)
        bottom.plot(trials, t2, style, color=colour, lw=1.0, ms=3, label=axis)
    top.set_ylabel("A1 [1]")
    bottom.set_ylabel("T2 [ms]")
    bottom.set_xlabel("LIST trial (the last: the final trial, on the best parameters)")
    top.legend(fontsize=7)
    top.set_title("LIST: the learned A1 and T2 per trial (eq. 19, eq. 20)", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-list-parameters.png")
    return "fig-list-parameters.png"


def plot_window(plt, out_dir, summary, signals):
    """The residual window alone (t_i to t_f), every mode's final run on one axis, log scale."""
    import numpy as np

    shown = [m for m in dict.fromkeys(r["mode"] for r in summary["runs"])]
    fig, ax = plt.subplots(figsize=(8, 3.8))
    for k, mode in enumerate(shown):
        run = final_run(summary, mode)
        t, nu = signals(run)
        start, end = window_of(run)
        inside = (t >= start) & (t <= end)
        # Floored at 10 µm/s², far below the sensor's noise, so that a log scale can hold a zero.
        ax.semilogy(t[inside] - start, np.maximum(norm_of(nu)[inside], 1e-5),
                    lw=1.2 if mode in ("none", "list", "mlist") else 0.7,
                    color=MODE_COLOURS.get(mode, plt.get_cmap("tab10")(k % 10)), label=f"{mode}: M {run['M']:.3f}")
    ax.set_xlabel("t − t_i [s]")
    ax.set_ylabel("|ν| [m/s²]")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("The residual window: each mode's final run", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-window.png")
    return "fig-window.png"


def plot_mlist_shapers(plt, out_dir, summary):
    """MLIST's learned parameters: the FIR's impulses of every trial (the final one solid)."""
    runs = [r for r in summary["runs"] if r["mode"] == "mlist"]
    if not runs:
        return None
    fig, ax = plt.subplots(figsize=(8, 3.6))
    cmap = plt.get_cmap("viridis")
    for k, run in enumerate(runs):
        shaper = next((run["shaper"][a] for a in AXES if run["shaper"][a]["type"] == "mlist"), None)
        if shaper is None:
            continue
        t_ms = [1e3 * t for t in shaper["T"]]
        final = k == len(runs) - 1
        if final:
            ax.stem(t_ms, shaper["A"], linefmt="C3-", markerfmt="C3o", basefmt=" ", label=f"trial {k + 1} (final)")
        else:
            ax.plot(t_ms, shaper["A"], "-", color=cmap(k / max(1, len(runs) - 1)), lw=0.8, alpha=0.7,
                    label=f"trial {k + 1} ({run['mlist']['step']})")
    ax.set_xlabel("impulse time [ms]")
    ax.set_ylabel("amplitude [1]")
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax.set_title("MLIST: the learned FIR shaper trial by trial (the first moving axis's)", fontsize=10)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-mlist-shaper.png")
    return "fig-mlist-shaper.png"


def plot_delay(plt, out_dir, summary):
    """M against the delay each mode's shaper adds: a point per mode of the launch (its final run),
    and MLIST's delay budget; what a shaper's vibration costs in time."""
    points = []
    for mode in dict.fromkeys(r["mode"] for r in summary["runs"]):
        run = final_run(summary, mode)
        delay = added_delay_s(run)
        if delay is not None:
            points.append((mode, delay, run["M"]))
    if len(points) < 2:
        return None
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for mode, delay, M in points:
        colour = MODE_COLOURS.get(mode, "#555555")
        ax.plot(1e3 * delay, M, "o", color=colour, ms=6 if mode in MODE_COLOURS else 5)
        label = f"{mode} (final trial)" if mode in ("list", "mlist") else mode
        ax.annotate(label, (1e3 * delay, M), textcoords="offset points", xytext=(5, 3), fontsize=7)
    budget = summary["result"].get("mlist_max_delay_s")
    if budget:
        setting = summary["config"].get("mlist_max_delay", "")
        setting = f"{setting} s" if setting[:1].isdigit() else setting
        ax.axvline(1e3 * budget, color=MODE_COLOURS["mlist"], ls=":", lw=0.8,
                   label=f"MLIST's delay budget ({setting}: {1e3 * budget:.0f} ms)")
        ax.legend(fontsize=7, loc="upper right")
    ax.set_yscale("log")
    ax.set_xlabel("added delay: the shaper's last impulse [ms]")
    ax.set_ylabel("M [m/s] (log)")
    skipped = " (TVIST not drawn: its delay varies along the move)" if final_run(summary, "tvist") else ""
    ax.set_title("Residual vibration against the delay each shaper adds" + skipped, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save(plt, fig, out_dir, "fig-delay.png")
    return "fig-delay.png"
