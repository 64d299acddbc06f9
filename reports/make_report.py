#!/usr/bin/python3
"""Draws the oilc report from the data `oilc report --output DIR` wrote, and writes DIR/index.html.

Every figure is computed from the CSV files in DIR alone (no call back into oilc), so the report
regenerates from its data. Run with Debian's /usr/bin/python3 (numpy, matplotlib).
"""
import csv
import html
import json
import os
import sys
import textwrap
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GAINS = [0.1, 0.5, 1.0]


def read_csv(folder, name):
    with open(os.path.join(folder, name), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"make_report: {name} is empty")
    return rows


def read_json(folder, name):
    with open(os.path.join(folder, name)) as f:
        return json.load(f)


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def eigen_panels(folder, csv_name, png, x_of, xlabel, title):
    """3 x 3 panels of |lambda_i| versus T: rows k_l, columns k_f (Figures 3.4 and 3.5)."""
    data = defaultdict(lambda: defaultdict(list))
    for r in read_csv(folder, csv_name):
        key = (float(r["kf"]), float(r["kl"]))
        data[key][int(r["eig"])].append((x_of(r), float(r["abs"])))
    fig, axes = plt.subplots(3, 3, figsize=(11, 8.5), sharex=True)
    for i, kl in enumerate(GAINS):
        for j, kf in enumerate(GAINS):
            ax = axes[i][j]
            branches = data[(kf, kl)]
            # the eigenvalues of each T come sorted by modulus: plot the k-th largest as a curve
            for k in sorted(branches):
                pts = sorted(branches[k])
                ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1.2, label=f"|lambda_{k + 1}|")
            ax.axhline(1.0, color="k", lw=0.6, ls=":")
            ax.axhline(abs(kf - kl), color="gray", lw=0.6, ls="--")
            ax.set_ylim(0, 1.2)
            ax.set_title(f"k_f = {kf}, k_l = {kl}", fontsize=9)
            ax.grid(alpha=0.3)
            if i == 2:
                ax.set_xlabel(xlabel)
            if j == 0:
                ax.set_ylabel("|lambda| [-]")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, folder, png)


def locus(folder, csv_name, png, title):
    rows = read_csv(folder, csv_name)
    meta = read_json(folder, csv_name + ".json")
    kl = np.array([float(r["kl"]) for r in rows if r["is_max"] == "1"])
    re = np.array([float(r["re"]) for r in rows if r["is_max"] == "1"])
    im = np.array([float(r["im"]) for r in rows if r["is_max"] == "1"])
    fig, ax = plt.subplots(figsize=(7.5, 6))
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(t), np.sin(t), color="tab:blue", lw=1.2, label="unit circle")
    sc = ax.scatter(re, im, c=kl, cmap="autumn", s=8, label="lambda_max (colour: k_l)")
    fig.colorbar(sc, ax=ax, label="k_l [-]", shrink=0.8)
    for c in meta["crossings"]:
        ax.plot(c["eigenvalue"][0], c["eigenvalue"][1], "kx", ms=10)
        value = 0.0 if abs(c["parameter"]) < 1e-8 else c["parameter"]
        ax.annotate(f"k_l = {value:.6f}", (c["eigenvalue"][0], c["eigenvalue"][1]),
                    textcoords="offset points", xytext=(6, 10 if c["leaving"] else -16), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("Re lambda")
    ax.set_ylabel("Im lambda")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("\n".join(textwrap.wrap(title, 60)), fontsize=10)
    return save(fig, folder, png), meta["crossings"]


def figure37(folder):
    rows = read_csv(folder, "fig3_7.csv")
    by_t = defaultdict(list)
    for r in rows:
        by_t[float(r["T"])].append(float(r["abs"]))
    ts = sorted(by_t)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    mat = np.array([sorted(by_t[t], reverse=True) for t in ts])
    for k in range(mat.shape[1] - 1):
        ax.plot(ts, mat[:, k], color="tab:blue", lw=0.4)
    ax.plot(ts, mat[:, -1], color="tab:red", lw=1.5, label="smallest |lambda| (goes to 0)")
    ax.plot([], [], color="tab:blue", label="the other 240 |lambda_i|")
    ax.axhline(0.2, color="gray", ls="--", lw=0.8, label="|k_f - k_l| = 0.2")
    ax.axhline(1.0, color="k", ls=":", lw=0.8)
    ax.axvline(0.2 / 240, color="gray", lw=0.6)
    ax.axvline(1.2 / 240, color="gray", lw=0.6)
    ax.set_xlabel("waypoint duration T = T_iter / 240 [s]")
    ax.set_ylabel("|lambda_i| [-]")
    ax.set_ylim(0, 1.1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("All eigenvalues of the 240-waypoint system, k_f = 0.8, k_l = 1 (thesis Figure 3.7)",
                 fontsize=10)
    return save(fig, folder, "fig3_7.png")


def regions(folder):
    fig, all_axes = plt.subplots(1, 4, figsize=(19, 4.8), gridspec_kw={"width_ratios": [1, 1, 1, 1.1]})
    axes, zoom = all_axes[:3], all_axes[3]
    summary = []
    for ax, t in zip(axes, ["1.2", "1.8", "2.4"]):
        name = f"region_240_{t}.csv"
        rows = read_csv(folder, name)
        meta = read_json(folder, name + ".json")
        kf = sorted({float(r["kf"]) for r in rows})
        kl = sorted({float(r["kl"]) for r in rows})
        fi = {v: i for i, v in enumerate(kf)}
        li = {v: i for i, v in enumerate(kl)}
        rho = np.zeros((len(kl), len(kf)))
        wrong = np.zeros((len(kl), len(kf)))
        for r in rows:
            i, j = li[float(r["kl"])], fi[float(r["kf"])]
            rho[i, j] = float(r["spectral_radius"])
            s, rule = r["stable"] == "1", r["rule_stable"] == "1"
            wrong[i, j] = 1 if (rule and not s) else (-1 if (s and not rule) else 0)
        ext = [kf[0], kf[-1], kl[0], kl[-1]]
        im = ax.imshow(np.minimum(rho, 2.0), origin="lower", extent=ext, aspect="auto", cmap="viridis")
        ax.contour(kf, kl, rho, levels=[1.0], colors="white", linewidths=1.2)
        kk = np.array(kf)
        ax.plot(kk, kk + 1, "w--", lw=1)
        ax.plot(kk, kk - 1, "w--", lw=1)
        ys, xs = np.nonzero(wrong > 0)
        ax.scatter([kf[x] for x in xs], [kl[y] for y in ys], s=3, c="red", label="rule: stable, true: unstable")
        ys, xs = np.nonzero(wrong < 0)
        ax.scatter([kf[x] for x in xs], [kl[y] for y in ys], s=3, c="cyan", label="rule: unstable, true: stable")
        ax.set_title(f"T_iter = {t} s, n = 240: {meta['false_stable_cells']} / {meta['false_unstable_cells']} cells",
                     fontsize=9)
        ax.set_xlabel("k_f [-]")
        summary.append((t, meta))
        # exact upper end of the stable k_l interval per k_f (theta route), minus the rule's k_f + 1
        pts = [(r["kf"], r["stable_kl"][0][1] - (r["kf"] + 1.0)) for r in meta.get("rows", []) if r["stable_kl"]]
        zoom.plot([p[0] for p in pts], [p[1] for p in pts], label=f"T_iter = {t} s")
    axes[0].set_ylabel("k_l [-]")
    axes[0].legend(fontsize=7, loc="upper left")
    zoom.axhline(0.0, color="k", lw=0.8)
    zoom.set_xlabel("k_f [-]")
    zoom.set_ylabel("true upper k_l limit - (k_f + 1) [-]")
    zoom.set_title("below 0: the rule accepts unstable gains", fontsize=9)
    zoom.grid(alpha=0.3)
    zoom.legend(fontsize=8)
    fig.colorbar(im, ax=list(axes), label="spectral radius rho (clipped at 2)")
    fig.suptitle("Stability maps: rho(A) < 1 inside the white contour; dashed: the rule |k_f - k_l| < 1 (3.39)")
    return save(fig, folder, "regions.png"), summary


def trajectories(folder):
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, name, label in [(axes[0], "sim_fig4_2_off.csv", "without learning"),
                            (axes[1], "sim_fig4_2_on.csv", "with VRP-OILC (k_f = k_l = 1)")]:
        rows = read_csv(folder, name)
        t = np.array([float(r["t"]) for r in rows])
        ax.plot(t, [float(r["v_d_y"]) for r in rows], "k", lw=1, label="v_d (desired)")
        ax.plot(t, [float(r["v_m_y"]) for r in rows], "tab:red", lw=1, label="v_m (measured)")
        ax.plot(t, [float(r["v_c_y"]) for r in rows], "tab:green", lw=0.8, alpha=0.7, label="v_c (commanded)")
        ax.set_ylabel("lateral VRP y [m]")
        ax.set_title(label, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=3)
    axes[1].set_xlabel("t [s]")
    fig.suptitle("Point mass, straight walk T_SS 0.9 s, T_DS 0.3 s, 0.15 m steps, 30 N lateral push")
    return save(fig, folder, "sim_fig4_2.png")


def iteration_errors(folder, name, png, title, field="e_m"):
    runs = defaultdict(list)
    for r in read_csv(folder, name):
        runs[r["run"]].append((int(r["iteration"]), 1e3 * float(r[field])))
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for label, pts in runs.items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=label)
    ax.set_xlabel("iteration i")
    ax.set_ylabel("average measured VRP error e_m,i (3.14) [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    return save(fig, folder, png)


def previous_iteration(folder):
    rows = read_csv(folder, "sim_fig3_2.csv")
    t = np.array([float(r["t"]) for r in rows])
    dv = np.array([float(r["v_m_y"]) - float(r["v_d_y"]) for r in rows])
    dx = np.array([float(r["xi_y"]) - float(r["xi_d_y"]) for r in rows])
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, dv, "tab:red", lw=1, label="v_m - v_d")
    ax.plot(t, dx, "tab:blue", lw=1, label="xi - xi_d")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("lateral deviation [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Learning from the previous iteration (3.16)-(3.19), 30 N lateral push (thesis Figure 3.2)",
                 fontsize=10)
    return save(fig, folder, "sim_fig3_2.png")


def prelearning(folder):
    """Figure 4.6 analog: e_m per iteration without / with pre-learning, and the predicted Delta V."""
    runs = defaultdict(list)
    for r in read_csv(folder, "prelearn_fig4_6.csv"):
        runs[r["run"]].append((int(r["iteration"]), 1e3 * float(r["e_m"])))
    series = defaultdict(list)
    for r in read_csv(folder, "prelearn_delta_v.csv"):
        series[r["series"]].append((float(r["t"]), 1e3 * float(r["sagittal"]), 1e3 * float(r["lateral"])))
    fig, axes = plt.subplots(1, 3, figsize=(17, 4.2))
    for label, pts in runs.items():
        axes[0].plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=label)
    axes[0].set_xlabel("iteration i")
    axes[0].set_ylabel("2-D average measured VRP error e_m,i (3.14) [mm]")
    axes[0].set_title("T_SS 0.7 s, T_DS 0.2 s, k_l 0.4, k_f 1 / 0.5 (thesis Figure 4.6)", fontsize=9)
    for k, name in ((1, "sagittal"), (2, "lateral")):
        ax = axes[k]
        for label, pts in series.items():
            style = dict(lw=2, color="k") if label == "prediction" else dict(lw=0.8, alpha=0.7)
            ax.plot([p[0] for p in pts], [p[k] for p in pts], label=label, **style)
        ax.set_xlabel("t in the iteration [s] (each walk on its own timing)")
        ax.set_ylabel(f"{name} Delta V [mm]")
        ax.set_title(f"{name}: prediction (3.10) for the fast walk and its neighbours", fontsize=9)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    np_run, p_run = list(runs.values())[0], list(runs.values())[1]
    lifted = "; ".join(f"{r['run']}, iteration {r['iteration']}: {1e3 * float(r['simulated_e_m_lateral']):.2f} mm "
                       f"simulated, {1e3 * float(r['lifted_e_m_lateral']):.2f} mm lifted model"
                       for r in read_csv(folder, "prelearn_lifted.csv"))
    caption = ("Counterpart of Figure 4.6: a database of the 12 walks of Table A.2 (k_l,sa = 1, k_l,la = 0.5, "
               "k_f = 1 / 0.5) learned under the same repetitive errors as the fast test walk (30 N lateral push, "
               "10 mm CoP offsets, 3 N s touchdown impulses, 5 % mass error). Iteration 0: "
               f"{p_run[0][1]:.2f} mm with pre-learning vs {np_run[0][1]:.2f} mm without; iteration 1: "
               f"{p_run[1][1]:.2f} vs {np_run[1][1]:.2f} mm; last: {p_run[-1][1]:.2f} vs {np_run[-1][1]:.2f} mm. "
               "The third run uses (3.7) and (3.9) as printed (Sigma, index ratio). Right: the phase-aligned "
               "prediction and the samples it weights (time axes of their own walks). Under the 30 N push alone "
               "(the lifted model's constant disturbance), the iteration map from the initial list predicts the "
               "lateral error of iterations 0 and 1: " + lifted + ".")
    return save(fig, folder, "prelearn_fig4_6.png"), caption, "prelearn_fig4_6.csv"


ERROR_UNITS = {"mass_error": "true / model mass - 1 [-]", "height_error": "CoM height error [m]",
               "actuation_lag": "actuation lag [s]", "delay_samples": "delay [ms at 1 kHz]"}


def robustness(folder):
    """rho of the thesis's gains against each plant error alone (both error signals)."""
    rows = read_csv(folder, "robust_sensitivity.csv")
    fig, axes = plt.subplots(1, 4, figsize=(19, 4.2), sharey=True)
    series = defaultdict(list)
    for r in rows:
        series[(r["error"], r["gains"], r["mode"])].append((float(r["value"]), float(r["spectral_radius"])))
    styles = {("toro", "measured"): "C0-", ("toro", "commanded"): "C0--",
              ("section-4.1", "measured"): "C1-", ("section-4.1", "commanded"): "C1--"}
    for ax, error in zip(axes, ERROR_UNITS):
        for (gains, mode), style in styles.items():
            pts = sorted(series[(error, gains, mode)])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, marker=".", label=f"{gains}, {mode} error")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel(ERROR_UNITS[error])
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("spectral radius rho [-]")
    axes[0].set_ylim(0, 1.6)
    axes[0].legend(fontsize=7)
    fig.suptitle("The thesis's gains on a robot that is not the model: rho against each plant error alone "
                 "(n = 240, T_iter = 2.4 s)")
    return save(fig, folder, "robust_sensitivity.png")


def tolerance_table(folder):
    rows = read_csv(folder, "robust_tolerance.csv")
    out = ["<table><tr><th>gains</th><th>error signal</th><th>error</th><th>direction</th>"
           "<th>largest tolerated (rho reaches 1)</th></tr>"]
    for r in rows:
        limit = r["limit"] if r["within_range"] == "1" else f"stable to the end of the range ({r['limit']})"
        out.append(f"<tr><td>{html.escape(r['gains'])}</td><td>{html.escape(r['mode'])}</td>"
                   f"<td>{html.escape(ERROR_UNITS[r['error']])}</td><td>{html.escape(r['direction'])}</td>"
                   f"<td>{html.escape(limit)}</td></tr>")
    out.append("</table>")
    return "".join(out)


def robust_region(folder):
    rows = read_csv(folder, "robust_region_2.4.csv")
    meta = read_json(folder, "robust_region_2.4.csv.json")
    kf = sorted({float(r["kf"]) for r in rows})
    kl = sorted({float(r["kl"]) for r in rows})
    rho = np.zeros((len(kl), len(kf)))
    for r in rows:
        rho[kl.index(float(r["kl"])), kf.index(float(r["kf"]))] = float(r["worst_spectral_radius"])
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    im = ax.pcolormesh(kf, kl, np.minimum(rho, 2.0), shading="nearest", cmap="viridis")
    ax.contour(kf, kl, rho, levels=[1.0], colors="white", linewidths=1.2)
    ax.set_xlabel("k_f [-]")
    ax.set_ylabel("k_l [-]")
    box = meta["uncertainty"]
    ax.set_title("worst rho over mass %s, height %s m, lag %s s" % (box["mass_error"], box["height_error"],
                                                                  box["actuation_lag"]), fontsize=8)
    fig.colorbar(im, ax=ax, label="worst-case spectral radius (clipped at 2)")
    return save(fig, folder, "robust_region.png")


def noise(folder):
    """Predicted stationary RMS of u = v_l - v_d and v_c - v_d over k_l, with the Monte Carlo."""
    rows = read_csv(folder, "noise_vs_kl.csv")
    meta = read_json(folder, "noise_vs_kl.csv.json")["parameters"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, mode in zip(axes, ["measured", "commanded"]):
        rs = sorted((r for r in rows if r["mode"] == mode), key=lambda r: float(r["kl"]))
        kl = np.array([float(r["kl"]) for r in rs])
        for key, lo, hi, colour, label in [("offset", "mc_lo", "mc_hi", "C0", "u = v_l - v_d"),
                                           ("commanded", "mc_commanded_lo", "mc_commanded_hi", "C1", "v_c - v_d")]:
            pred = np.array([float(r[f"predicted_rms_{key}"]) for r in rs]) * 1e3
            mc = np.array([float(r[f"mc_rms_{key}"]) for r in rs]) * 1e3
            err = np.array([[float(r[f"mc_rms_{key}"]) - float(r[lo]), float(r[hi]) - float(r[f"mc_rms_{key}"])]
                            for r in rs]).T * 1e3
            ax.plot(kl, pred, colour + "-", label=f"{label}: Lyapunov prediction")
            ax.errorbar(kl, mc, yerr=err, fmt=colour + "o", ms=4, capsize=3,
                        label=f"{label}: Monte Carlo ({meta['seeds']} seeds, 95 %)")
        asym = np.array([float(r["asymptote_rms_offset"]) for r in rs]) * 1e3
        ax.plot(kl, asym, "k:", label="no plant error, e^{-T_iter/b} -> 0: k_l sigma / sqrt(1 - (k_f - k_l)^2)")
        ax.set_xlabel("learning gain k_l [-]")
        ax.set_title(f"{mode}-error learning")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("stationary RMS [mm]")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Error-signal noise sigma = {meta['sigma'] * 1e3:g} mm: what k_l feeds into the next iteration "
                 f"(k_f = {meta['kf']:g}, n = {meta['waypoints']}, T_iter = {meta['t_iter']} s, "
                 f"{meta['mass_error'] * 100:g} % mass error, {meta['dt_s'] * 1e3:g} ms loop)")
    return save(fig, folder, "noise_vs_kl.png")


def pareto(folder):
    """The front of convergence against noise over k_l, the thesis's gains marked."""
    rows = [r for r in read_csv(folder, "pareto_front.csv") if r["converges"] == "1"]
    meta = read_json(folder, "pareto_front.csv.json")
    sigma = meta["noise_sigma"]
    kl = np.array([float(r["kl"]) for r in rows])
    rms = np.array([float(r["stochastic_rms"]) for r in rows]) / sigma
    rho = np.array([float(r["worst_spectral_radius"]) for r in rows])
    its = np.array([float(r["iterations_to_10x"]) if r["iterations_to_10x"] else np.nan for r in rows])
    front = np.array([r["on_front"] == "1" for r in rows])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    for ax, y, label in [(axes[0], rho, "worst-case spectral radius rho [-]"),
                         (axes[1], its, "iterations to reduce a repetitive error 10-fold")]:
        ax.scatter(rms[~front], y[~front], c="0.6", s=14, label="dominated gains")
        order = np.argsort(rms[front])
        ax.plot(rms[front][order], y[front][order], "C0o-", ms=4, label="Pareto front (rho against noise)")
        for k, v, yy in zip(kl, rms, y):
            if abs(round(k / 0.25) * 0.25 - k) < 1e-9:
                ax.annotate(f"{k:g}", (v, yy), textcoords="offset points", xytext=(4, 4), fontsize=7)
        for t, marker in zip(meta["thesis_gains"], ["*", "P"]):
            value = t["worst_spectral_radius"] if y is rho else t["iterations_to_10x"]
            ax.plot(t["stochastic_rms"] / sigma, value, "C3" + marker, ms=13,
                    label=f"{t['label']}: k_l = {t['kl']:g}")
        ax.set_xlabel("stationary RMS of v_m - v_d per unit noise sigma [m/m]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].set_yscale("log")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Choosing k_l by the trade-off: k_f = {meta['model']['kf_ss']:g} (SS) / {meta['model']['kf_ds']:g} "
                 f"(DS), {meta['model']['mode']}-error learning, n = {meta['model']['waypoints']}, "
                 f"T_iter = {meta['t_iter'][0]:g} s; labels: k_l")
    return save(fig, folder, "pareto_front.png")


def q_filter(folder):
    """What the Q-filter buys (worst-case rho over a plant box) and costs (nominal rho, residual, noise)."""
    rows = sorted(read_csv(folder, "q_filter.csv"), key=lambda r: float(r["smoothing_ms"]))
    meta = read_json(folder, "q_filter.csv.json")["parameters"]
    tau = np.array([float(r["smoothing_ms"]) for r in rows])
    col = lambda key: np.array([float(r[key]) for r in rows])  # noqa: E731
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    ax = axes[0]
    box = meta["box"]
    ax.plot(tau, col("worst_spectral_radius"), "C3o-",
            label=f"buys: worst rho over mass_error {box['mass_error']}, actuation_lag {box['actuation_lag']} s")
    ax.plot(tau, col("nominal_spectral_radius"), "C0s-",
            label=f"costs: nominal rho, k_f = {meta['kf_ss']:g} / {meta['kf_ds']:g}, k_l = {meta['kl']:g}")
    ax.plot(tau, col("nominal_spectral_radius_section41"), "C7^--",
            label=f"nominal rho, k_f = k_l = {meta['section41_kl']:g} (Section 4.1)")
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_xlabel("Q-filter smoothing time dt_ILC sqrt(w/2) [ms]")
    ax.set_ylabel("spectral radius rho [-]")
    ax.set_title("convergence")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.plot(tau, col("repetitive_residual") * 1e3, "C1o-", label="repetitive residual mean |E(v_m - v_d)|")
    ax.plot(tau, col("stochastic_rms") * 1e3, "C2s-", label="stochastic RMS of v_m - v_d")
    ax.plot(tau, col("rms_offset") * 1e3, "C4^--", label="stochastic RMS of u = v_l - v_d")
    ax.set_xlabel("Q-filter smoothing time dt_ILC sqrt(w/2) [ms]")
    ax.set_ylabel("lateral VRP error or offset [mm]")
    ax.set_title(f"{meta['push_force_lateral']:g} N push, sigma = {meta['noise_sigma'] * 1e3:g} mm, "
                 f"{meta['noise_mass_error'] * 100:g} % mass error, {meta['noise_sample_time'] * 1e3:g} ms loop",
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    for a in axes:
        a.set_xticks(tau, [f"{t:g}\n(w = {r['q_filter']})" for t, r in zip(tau, rows)])
    fig.suptitle(f"The Q-filter: what it buys and what it costs (n = {meta['waypoints']}, dt_ILC = "
                 f"{meta['dt_ilc'] * 1e3:g} ms, T_iter = {meta['t_iter']:g} s, {meta['mode']}-error learning)")
    return save(fig, folder, "q_filter.png")


FREQUENCY_CASES = [("frequency_kl0.5", "C0-"), ("frequency_kl1", "C7-"), ("frequency_kl1.4", "C1-"),
                   ("frequency_kl1.8", "C3-"), ("frequency_kl0.5_mismatch", "C0--"), ("frequency_kl1_mismatch", "C7--")]


def frequency(folder):
    """|H(e^{i theta})| over frequency and the Nyquist curve of H, with the unit level / circle."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for stem, style in FREQUENCY_CASES:
        rows = read_csv(folder, stem + ".csv")
        meta = read_json(folder, stem + ".csv.json")
        p = meta["parameters"]
        f = np.array([float(r["frequency_hz"]) for r in rows])
        mag = np.array([float(r["magnitude"]) for r in rows])
        re = np.array([float(r["re"]) for r in rows])
        im = np.array([float(r["im"]) for r in rows])
        plant = " (mass +30 %, lag 60 ms)" if "mismatch" in stem else ""
        label = (f"k_f = {p['kf_ss']:g}, k_l = {p['kl_lateral']:g}{plant}: max |H| {meta['max_gain']:.4f}, "
                 f"rho {meta['spectral_radius']:.4f}")
        axes[0].plot(f[f > 0], mag[f > 0], style, lw=1.2, label=label)  # log axis: theta = 0 left out
        axes[1].plot(re, im, style, lw=1.2, marker="o" if np.ptp(re) < 0.01 else None, ms=4, markevery=[0])
        axes[1].plot(re, -im, style, lw=0.6, alpha=0.5)  # theta < 0: the conjugate
    axes[0].axhline(1.0, color="k", lw=0.8, ls=":", label="|H| = 1: the small-gain certificate's bound")
    axes[0].set_xlabel("frequency along the walk f = theta / (2 pi dt_ILC) [Hz]")
    axes[0].set_ylabel("|H(e^{i theta})| [-]")
    axes[0].set_xscale("log")
    axes[0].set_ylim(0, 1.1)
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower right")
    t = np.linspace(0, 2 * np.pi, 400)
    axes[1].plot(np.cos(t), np.sin(t), "k:", lw=0.8, label="unit circle")
    axes[1].plot([1], [0], "k+", ms=8)
    axes[1].set_aspect("equal")
    axes[1].set_xlabel("Re H [-]")
    axes[1].set_ylabel("Im H [-]")
    axes[1].set_title("Nyquist curve of H (faint: negative frequencies)", fontsize=9)
    axes[1].grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    fig.suptitle(f"The repetitive-control view: lambda^n = H(lambda), n = {p['waypoints']}, "
                 f"T_iter = {p['t_iter']:g} s (docs/frequency.md)")
    return save(fig, folder, "frequency.png")


def humanoid_trajectories(folder):
    fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
    for col, (name, label) in enumerate([("humanoid_fig4_2_off.csv", "without learning"),
                                         ("humanoid_fig4_2_on.csv", "with VRP-OILC (k_f = k_l = 1)")]):
        rows = read_csv(folder, name)
        t = np.array([float(r["t"]) for r in rows])
        for row, axis, what in [(0, "x", "sagittal"), (1, "y", "lateral")]:
            ax = axes[row][col]
            ax.plot(t, [float(r["v_d_" + axis]) for r in rows], "k", lw=1, label="v_d (desired)")
            ax.plot(t, [float(r["v_m_" + axis]) for r in rows], "tab:red", lw=0.8, label="v_m (force sensors)")
            ax.plot(t, [float(r["v_c_" + axis]) for r in rows], "tab:green", lw=0.8, alpha=0.7,
                    label="v_c (commanded)")
            ax.set_ylabel(f"{what} VRP {axis} [m]")
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(label, fontsize=9)
    axes[0][0].legend(fontsize=7, ncol=3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("Atlas in DART, Table A.1's mass errors: T_SS 0.9 s, T_DS 0.3 s, 0.15 m steps (thesis Figure 4.2)")
    return save(fig, folder, "humanoid_fig4_2.png")


def humanoid_predictions(folder):
    rows = read_csv(folder, "humanoid_predictions.csv")
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    measured, nominal, fitted = [], [], []
    for r in rows:
        if not r["measured"]:
            continue
        measured.append(float(r["measured"]))
        nominal.append(float(r["nominal"]))
        fitted.append(float(r["fitted"]))
    lo, hi = 0.0, max(measured + nominal + fitted) * 1.1
    ax.plot([lo, hi], [lo, hi], "k:", lw=1, label="prediction = measurement")
    ax.plot(measured, nominal, "s", mfc="none", label="nominal model (the thesis's)")
    ax.plot(measured, fitted, "o", label="fitted from 3 iterations of the log (oilc fit)")
    ax.set_xlabel("measured rate on the humanoid [per iteration]")
    ax.set_ylabel("predicted spectral radius")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("oilc validate over gain pairs", fontsize=10)
    table = ["<table><tr><th>k_f SS/DS</th><th>k_l</th><th>measured</th><th>nominal</th><th>fitted</th>"
             "<th>sampled (every mode)</th><th>robust worst</th><th>kappa</th><th>force scale h</th></tr>"]
    for r in rows:
        def f(key, digits=4):
            return f"{float(r[key]):.{digits}f}" if r[key] else "not resolved"
        table.append(f"<tr><td>{r['kf_ss']}/{r['kf_ds']}</td><td>{r['kl']}</td><td>{f('measured')}</td>"
                     f"<td>{f('nominal')}</td><td>{f('fitted')}</td><td>{f('fitted_sampled')}</td>"
                     f"<td>{f('robust')}</td><td>{f('kappa')}</td><td>{f('force_scale')}</td></tr>")
    table.append("</table>")
    return save(fig, folder, "humanoid_predictions.png"), "".join(table)


def humanoid_section(folder, verdict_colour):
    if not os.path.exists(os.path.join(folder, "humanoid_claims.json")):
        return []
    claims = read_json(folder, "humanoid_claims.json")
    parts = ["<h2>The whole-body simulation: Section 4.1 on a humanoid</h2>",
             "<p>Atlas (DART's atlas_v3_no_head.urdf) in DART at 1 kHz, its link masses redistributed as in "
             "Table A.1 at constant total mass, under the toolkit's whole-body torque controller; the learner "
             "and the DCM controller are the point mass's. Claims judged on it (<code>oilc claims --plant "
             "humanoid</code>):</p>",
             "<table><tr><th>thesis</th><th>claim</th><th>measured</th><th>verdict</th></tr>"]
    for c in claims:
        parts.append(f"<tr><td>{html.escape(c['source'])}</td><td>{html.escape(c['statement'])}</td>"
                     f"<td>{html.escape(c['measured'])}<br><code>{html.escape(c['command'])}</code></td>"
                     f"<td style='background:{verdict_colour.get(c['verdict'], '#fff')}'><b>"
                     f"{html.escape(c['verdict'])}</b></td></tr>")
    parts.append("</table>")
    png_pred, table = humanoid_predictions(folder)
    figs = [
        (humanoid_trajectories(folder), "Figure 4.2 on the humanoid: the VRP the force sensors measure (2.16) "
         "against the desired one, without and with learning.", "humanoid_fig4_2_on.csv"),
        (iteration_errors(folder, "humanoid_fig4_4.csv", "humanoid_fig4_4.png",
                          "Atlas: constant versus varying k_f (thesis Figure 4.4)"),
         "Figure 4.4 on the humanoid: the average measured VRP error per iteration without learning, with a "
         "constant k_f = 1 and with k_f = 0.5 in DS (k_l = 1).", "humanoid_fig4_4.csv"),
        (iteration_errors(folder, "humanoid_fig4_5.csv", "humanoid_fig4_5.png",
                          "Atlas: the average measured VRP error for several k_l, k_f = 1 / 0.5 (thesis Figure 4.5)"),
         "Figure 4.5 on the humanoid.", "humanoid_fig4_5.csv"),
        (png_pred, "The learning rate the humanoid shows (the decay of the iteration-to-iteration change of the "
         "learned offsets, docs/validation.md) against the spectral radius of the thesis's model and of the "
         "mismatch model fitted from the first 3 iterations of the same walk's log.", "humanoid_predictions.csv"),
    ]
    for png, caption, data in figs:
        parts.append(f"<figure><img src='{png}' alt='{html.escape(png)}'><figcaption>{html.escape(caption)} "
                     f"Data: <a href='{data}'>{data}</a>.</figcaption></figure>")
    parts.append(table)
    return parts


def main(folder):
    claims = read_json(folder, "claims.json")
    figs = []
    figs.append((eigen_panels(folder, "fig3_4.csv", "fig3_4.png", lambda r: float(r["T"]),
                              "T = T_iter [s]", "One waypoint: |lambda_i| versus T (thesis Figure 3.4)"),
                 "Reproduces Figure 3.4: the two eigenvalue moduli of the one-waypoint matrix (3.34) for "
                 "T from 0.01 s to 2.4 s; rows k_l, columns k_f; dashed |k_f - k_l|, dotted 1. Differs from "
                 "the thesis's reading in one place: k_f = 0.5, k_l = 1 also exceeds 1, for T up to 0.03 s.",
                 "fig3_4.csv"))
    figs.append((eigen_panels(folder, "fig3_5.csv", "fig3_5.png", lambda r: float(r["T"]),
                              "waypoint duration T = T_iter / 2 [s]",
                              "Two waypoints: |lambda_i| versus T (thesis Figure 3.5)"),
                 "Reproduces Figure 3.5: the three eigenvalue moduli of the two-waypoint matrix (3.61), "
                 "T from 0.01 s to 1.2 s (T_iter 0.02 s to 2.4 s).", "fig3_5.csv"))
    png, c36 = locus(folder, "fig3_6.csv", "fig3_6.png",
                     "Maximum-eigenvalue locus, two waypoints, k_f = 1, T_iter = 2.4 s (thesis Figure 3.6)")
    figs.append((png, "Reproduces Figure 3.6: the eigenvalue of largest modulus for k_l from -1.2 to 2.2, "
                      "tracked by continuity; crosses at " +
                 ", ".join(f"k_l = {c['parameter']:.7f}" for c in c36) + ".", "fig3_6.csv"))
    figs.append((figure37(folder), "Reproduces Figure 3.7 with T = T_iter / 240 on the x axis. The 240 "
                 "moduli approach 0.2 from above (0.2059 at T_iter = 1.2 s, 0.20016 at 2.4 s).", "fig3_7.csv"))
    png, c38 = locus(folder, "fig3_8.csv", "fig3_8.png",
                     "Maximum-eigenvalue locus, 240 waypoints, k_f = 1, T_iter = 2.4 s (thesis Figure 3.8)")
    figs.append((png, "Reproduces Figure 3.8. Unlike the thesis's statement that it is exactly Figure 3.6, "
                      "the 240-waypoint locus leaves the unit circle earlier: " +
                 ", ".join(f"k_l = {c['parameter']:.7f}" for c in c38) + ".", "fig3_8.csv"))
    png, summary = regions(folder)
    figs.append((png, "The (k_f, k_l) stability map of the 240-waypoint system at T_iter = 1.2, 1.8 and 2.4 s "
                      "(grid 0.01) with the rule |k_f - k_l| < 1 drawn over it. Red cells: the rule accepts "
                      "gains whose spectral radius is >= 1 (near k_l = k_f + 1); cyan: the reverse. " +
                 "; ".join(f"T_iter = {t} s: exact wrongly accepted area {m.get('area_rule_only', 0):.4f}"
                           for t, m in summary) + ".", "region_240_1.2.csv"))
    figs.append((trajectories(folder), "Counterpart of Figure 4.2 on the point mass (the thesis used OpenHRP "
                 "with modified link masses; here a 30 N lateral push): the measured VRP returns to the "
                 "desired one from the second iteration on.", "sim_fig4_2_on.csv"))
    figs.append((iteration_errors(folder, "sim_fig4_4.csv", "sim_fig4_4.png",
                                  "Constant versus varying k_f with non-repetitive touchdown impulses "
                                  "(thesis Figures 4.3, 4.4)"),
                 "Counterpart of Figures 4.3/4.4: 30 N push plus random touchdown impulses (2 N s). In the "
                 "point mass the constant k_f = 1 does not drift; forgetting in DS leaves a residual error.",
                 "sim_fig4_4.csv"))
    figs.append((iteration_errors(folder, "sim_fig4_5.csv", "sim_fig4_5.png",
                                  "Average measured VRP error per iteration for k_l = 0.4 ... 1.4, k_f = 1 / 0.5 "
                                  "(thesis Figure 4.5)"),
                 "Counterpart of Figure 4.5: higher k_l converges faster, but here the final error decreases "
                 "with k_l and k_l = 1.4 does not diverge (rho = 0.90).", "sim_fig4_5.csv"))
    figs.append(prelearning(folder))  # pre-learning, Section 3.1.3
    figs.append((previous_iteration(folder), "Reproduces Figure 3.2: the deviations grow from iteration to "
                 "iteration when the VRP is learned from the previous iteration.", "sim_fig3_2.csv"))
    figs.append((noise(folder), "Noise against k_l: the stationary RMS of the learned offset and of the commanded "
                 "VRP error under a white noise on the learner's error signal, predicted by the Lyapunov equation of "
                 "the sampled lifted model (lines) and measured in the closed-loop simulator (points, 95 % intervals). "
                 "A larger k_l learns faster and feeds more noise into the next iteration (docs/noise.md).",
                 "noise_vs_kl.csv"))
    figs.append((pareto(folder), "Choosing k_l by the trade-off (docs/gain-selection.md): every k_l of the grid "
                 "scored by its worst-case spectral radius (left) or its iterations to reduce a repetitive error "
                 "10-fold (right) against the stationary RMS of v_m - v_d it lets through from a white noise on the "
                 "learner's error signal (the numbers of oilc check, oilc eig and oilc noise). Blue: the gains no "
                 "other beats in both; red: the thesis's TORO gains. Above k_l = (k_f,SS + k_f,DS) / 2 both get worse.",
                 "pareto_front.csv"))
    figs.append((q_filter(folder), "The Q-filter (docs/lifted-model.md) over its smoothing time dt_ILC sqrt(w/2), "
                 "the figure that stays fixed when dt_ILC is refined. Left: what it buys, the worst spectral radius "
                 "over a box of plant errors (as oilc robust searches it), against what it costs in convergence on "
                 "the nominal plant (oilc eig); at k_f = k_l = 1 the filter stops the alternating offset profile from "
                 "being learned away. Right: the repetitive residual and the stochastic RMS of oilc noise under a "
                 "push and error-signal noise.",
                 "q_filter.csv"))
    figs.append((frequency(folder), "The repetitive-control view (docs/frequency.md): for constant gains the "
                 "eigenvalues solve lambda^n = H(lambda); if |H| < 1 on the unit circle (and H is stable) every "
                 "eigenvalue lies inside it. Left: |H| over frequency with the unit level; right: the Nyquist curve "
                 "with the unit circle. Solid: the nominal plant (k_f = k_l = 1 gives H = 0); dashed: the heaviest, "
                 "slowest plant of the docs' uncertainty box, where |H| peaks at the Nyquist frequency. The sidecars "
                 "give the certificate and the exact rho beside it (oilc frequency).", "frequency_kl0.5.csv"))
    robust_figs = [
        (robustness(folder), "The two gain sets of the thesis (TORO: k_l,sa = 1, k_l,la = 0.5, k_f = 1 / 0.5; "
         "Section 4.1: k_f = k_l = 1) against one plant error at a time, in continuous time (the delay in the "
         "1 kHz loop), for measured- (solid) and commanded-error (dashed) learning.", "robust_sensitivity.csv"),
        (robust_region(folder), "Robust (k_f, k_l) map at n = 240, T_iter = 2.4 s: every cell holds the "
         "worst spectral radius over the uncertainty box (quick grid); inside the white contour every plant "
         "in the box converges.", "robust_region_2.4.csv"),
    ]

    verdict_colour = {"holds": "#d7f5d7", "approximately": "#fff3c4", "fails": "#f8d0d0",
                      "not reproduced": "#e4e4f4", "reproduced by a force-scale error": "#d7f5d7",
                      "reproduced by an actuation delay": "#d7f5d7", "larger error, no divergence": "#fff3c4"}
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>oilc report</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
             "figure{margin:2em 0}img{max-width:100%}td,th{border:1px solid #bbb;padding:4px;vertical-align:top;"
             "font-size:0.9em}table{border-collapse:collapse}code{font-size:0.85em}</style></head><body>",
             "<h1>oilc: VRP-OILC analysis and verification report</h1>",
             "<p>Figures of the thesis's Sections 3.2-3.3 regenerated from the lifted model, the "
             "point-mass simulations that check them, and each claim against what the toolkit measured. "
             "Every figure is drawn from the CSV beside it; every number below comes from "
             "<code>oilc report</code> and <code>oilc claims</code>.</p>",
             "<h2>Claims</h2><table><tr><th>thesis</th><th>claim</th><th>measured</th><th>verdict</th></tr>"]
    for c in claims:
        parts.append(f"<tr><td>{html.escape(c['source'])}</td><td>{html.escape(c['statement'])}</td>"
                     f"<td>{html.escape(c['measured'])}<br><code>{html.escape(c['command'])}</code></td>"
                     f"<td style='background:{verdict_colour.get(c['verdict'], '#fff')}'><b>"
                     f"{html.escape(c['verdict'])}</b></td></tr>")
    parts.append("</table><h2>Figures</h2>")
    robust_parts = ["<h2>Robustness: a robot that is not the model</h2>",
                    "<p>How much of each plant error the thesis's gains tolerate alone (scan and bisection "
                    "on rho = 1; from <code>oilc report</code>):</p>", tolerance_table(folder)]
    for png, caption, data in robust_figs:
        robust_parts.append(f"<figure><img src='{png}' alt='{html.escape(png)}'><figcaption>{html.escape(caption)} "
                            f"Data: <a href='{data}'>{data}</a>.</figcaption></figure>")
    for png, caption, data in figs:
        parts.append(f"<figure><img src='{png}' alt='{html.escape(png)}'><figcaption>{html.escape(caption)} "
                     f"Data: <a href='{data}'>{data}</a>.</figcaption></figure>")
    parts.extend(robust_parts)
    parts.extend(humanoid_section(folder, verdict_colour))
    parts.append("</body></html>")
    with open(os.path.join(folder, "index.html.tmp"), "w") as f:
        f.write("\n".join(parts))
    os.replace(os.path.join(folder, "index.html.tmp"), os.path.join(folder, "index.html"))
    print(f"make_report: wrote {os.path.join(folder, 'index.html')} with {len(figs) + len(robust_figs)} figures")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "reports/out")
