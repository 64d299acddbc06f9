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
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

GAINS = [0.1, 0.5, 1.0]
plt.rcParams["figure.max_open_warning"] = 0  # build_figures keeps every figure open until it is saved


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


def figure(*args, **kwargs):
    """plt.subplots with the list of values the caption quotes (see quote())."""
    fig, axes = plt.subplots(*args, **kwargs)
    fig.oilc_quoted = []
    return fig, axes


def quote(fig, ax, axis, value, what):
    """Registers a value the caption or title quotes as read on `ax`'s `axis` ("x" or "y"):
    tests/report_figures.py checks that it lies inside that axis's limits."""
    fig.oilc_quoted.append((ax, axis, float(value), what))
    return value


def legend_right(ax, **kwargs):
    """The legend beside the axes, where it covers no data."""
    kwargs.setdefault("fontsize", 8)
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kwargs)


def legend_above(ax, ncol, **kwargs):
    """The legend in rows above the axes; the axes' title becomes the legend's, above its rows."""
    kwargs.setdefault("fontsize", 8)
    if ax.get_title():
        kwargs.setdefault("title", ax.get_title())
        kwargs.setdefault("title_fontsize", 9)
        ax.set_title("")
    return ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.02), borderaxespad=0.0, ncol=ncol, **kwargs)




def eigen_panels(folder, csv_name, x_of, xlabel, title):
    """3 x 3 panels of |lambda_i| versus T: rows k_l, columns k_f (Figures 3.4 and 3.5)."""
    data = defaultdict(lambda: defaultdict(list))
    for r in read_csv(folder, csv_name):
        key = (float(r["kf"]), float(r["kl"]))
        data[key][int(r["eig"])].append((x_of(r), float(r["abs"])))
    fig, axes = figure(3, 3, figsize=(11, 8.5), sharex=True, sharey=True)
    for i, kl in enumerate(GAINS):
        for j, kf in enumerate(GAINS):
            ax = axes[i][j]
            branches = data[(kf, kl)]
            # the eigenvalues of each T come sorted by modulus: plot the k-th largest as a curve
            for k in sorted(branches):
                pts = sorted(branches[k])
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color=f"C{k}", lw=1.2,
                        label=f"$|\\lambda_{k + 1}|$, the {['largest', 'second', 'third'][k]} modulus")
            ax.axhline(1.0, color="k", lw=0.6, ls=":", label="1: the stability bound")
            ax.axhline(abs(kf - kl), color="gray", lw=0.6, ls="--", label="$|k_f - k_l|$")
            ax.set_ylim(0, 1.2)
            ax.set_title(f"k_f = {kf}, k_l = {kl}", fontsize=9)
            ax.grid(alpha=0.3)
            if i == 2:
                ax.set_xlabel(xlabel)
            if j == 0:
                ax.set_ylabel("|lambda| [-]")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.955), ncol=len(labels), fontsize=9)
    fig.suptitle(title, y=0.99)
    return fig


def figure34(folder):
    fig = eigen_panels(folder, "fig3_4.csv", lambda r: float(r["T"]), "T = T_iter [s]",
                       "One waypoint: |lambda_i| versus T (thesis Figure 3.4)")
    return (fig, "Reproduces Figure 3.4 of the thesis: the two eigenvalue moduli of the one-waypoint matrix (3.34) "
            "for T from 0.01 s to 2.4 s; rows k_l, columns k_f. Differs from the thesis's reading in one place: "
            "k_f = 0.5, k_l = 1 also exceeds 1, for T up to 0.03 s.", "fig3_4.csv")


def figure35(folder):
    fig = eigen_panels(folder, "fig3_5.csv", lambda r: float(r["T"]), "waypoint duration T = T_iter / 2 [s]",
                       "Two waypoints: |lambda_i| versus T (thesis Figure 3.5)")
    return (fig, "Reproduces Figure 3.5: the three eigenvalue moduli of the two-waypoint matrix (3.61), T from "
            "0.01 s to 1.2 s (T_iter 0.02 s to 2.4 s).", "fig3_5.csv")


def max_locus(folder, csv_name):
    rows = [r for r in read_csv(folder, csv_name) if r["is_max"] == "1"]
    return (np.array([float(r["kl"]) for r in rows]), np.array([float(r["re"]) for r in rows]),
            np.array([float(r["im"]) for r in rows]), read_json(folder, csv_name + ".json")["crossings"])


def locus(folder, csv_name, title, other=None):
    """The maximum-eigenvalue locus over k_l; with `other` (a second locus's CSV and its label), a
    panel zoomed onto the crossing where the two loci leave the unit circle, where they differ."""
    kl, re, im, crossings = max_locus(folder, csv_name)
    if other is None:
        fig, ax = figure(figsize=(7.5, 6.4))
    else:
        fig, (ax, zoom) = figure(1, 2, figsize=(13.5, 6.2), gridspec_kw={"width_ratios": [1.5, 1]})
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(t), np.sin(t), color="tab:blue", lw=1.2, label="unit circle")
    sc = ax.scatter(re, im, c=kl, cmap="autumn", s=8, label="$\\lambda_{max}$ (colour: k_l)")
    fig.colorbar(sc, ax=ax, label="k_l [-]", shrink=0.8)
    for c in crossings:
        ax.plot(c["eigenvalue"][0], c["eigenvalue"][1], "kx", ms=10)
        value = 0.0 if abs(c["parameter"]) < 1e-8 else c["parameter"]
        ax.annotate(f"k_l = {value:.6f}", (c["eigenvalue"][0], c["eigenvalue"][1]),
                    textcoords="offset points", xytext=(6, 10 if c["leaving"] else -16), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("Re lambda [-]")
    ax.set_ylabel("Im lambda [-]")
    ax.grid(alpha=0.3)
    ax.set_title("\n".join(textwrap.wrap(title, 60)), fontsize=10, pad=28)
    handles = [ax.lines[0], sc]
    if other is not None:
        # The two loci lie on the same curve: where they differ is the k_l at which they leave the
        # circle. The right panel draws |lambda_max| over k_l around that crossing, for both.
        okl, ore, oim, ocross = max_locus(folder, other[0])
        mine = ([c for c in crossings if c["leaving"]] or crossings)[0]["parameter"]
        theirs = ([c for c in ocross if c["leaving"]] or ocross)[0]["parameter"]
        half = max(5 * abs(mine - theirs), 0.005)
        lo, hi = min(mine, theirs) - half, max(mine, theirs) + half
        for k, r, i, ls, colour, lab in ((kl, re, im, "-", "C3", "240 waypoints (this figure)"),
                                         (okl, ore, oim, "--", "0.4", other[1])):
            sel = (k >= lo - 0.02) & (k <= hi + 0.02)  # and the neighbouring steps, for the lines between
            zoom.plot(k[sel], np.hypot(r[sel], i[sel]), marker="o", ls=ls, color=colour, ms=4, lw=1.2, label=lab)
        zoom.axhline(1.0, color="tab:blue", lw=1.0, label="|lambda| = 1: the unit circle")
        zoom.axvline(quote(fig, zoom, "x", mine, "this locus's crossing"), color="C3", lw=0.8, ls=":")
        zoom.axvline(quote(fig, zoom, "x", theirs, "the other locus's crossing"), color="0.4", lw=0.8, ls=":")
        zoom.set_xlim(lo, hi)
        zoom.set_ylim(1 - 2 * half, 1 + 2 * half)
        zoom.set_xlabel("k_l [-]")
        zoom.set_ylabel("|lambda_max| [-]")
        zoom.set_title(f"zoom on the crossing at lambda = -1: |lambda_max| = 1\nat k_l = {mine:.5f} (240 "
                       f"waypoints, red) and {theirs:.5f} (two, grey)", fontsize=9)
        zoom.grid(alpha=0.3)
        zoom.oilc_clipped = "the neighbouring steps of the locus, drawn for the lines between them"
        zoom.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), fontsize=8)
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(handles), fontsize=8,
              borderaxespad=0.2)
    return fig, crossings


def figure36(folder):
    fig, c36 = locus(folder, "fig3_6.csv",
                     "Maximum-eigenvalue locus, two waypoints, k_f = 1, T_iter = 2.4 s (thesis Figure 3.6)")
    return (fig, "Reproduces Figure 3.6: the eigenvalue of largest modulus for k_l from -1.2 to 2.2, tracked by "
            "continuity; crosses at " + ", ".join(f"k_l = {c['parameter']:.7f}" for c in c36) + ".", "fig3_6.csv")


def figure38(folder):
    fig, c38 = locus(folder, "fig3_8.csv",
                     "Maximum-eigenvalue locus, 240 waypoints, k_f = 1, T_iter = 2.4 s (thesis Figure 3.8)",
                     other=("fig3_6.csv", "two waypoints (Figure 3.6)"))
    return (fig, "Reproduces Figure 3.8. Unlike the thesis's statement that it is exactly Figure 3.6, the "
            "240-waypoint locus leaves the unit circle earlier: " +
            ", ".join(f"k_l = {c['parameter']:.7f}" for c in c38) +
            ". The two loci trace the same curve in the plane, so the figure looks like Figure 3.6: they differ "
            "in the k_l at which a point is reached. The right panel draws |lambda_max| over k_l around the second "
            "crossing for both: the 240-waypoint locus (red) reaches 1 before the two-waypoint one (grey, "
            "dashed).", "fig3_8.csv")


def figure37(folder):
    rows = read_csv(folder, "fig3_7.csv")
    by_t = defaultdict(list)
    for r in rows:
        by_t[float(r["T"])].append(float(r["abs"]))
    ts = sorted(by_t)
    fig, ax = figure(figsize=(8, 4.5))
    mat = np.array([sorted(by_t[t], reverse=True) for t in ts])
    for k in range(mat.shape[1] - 1):
        ax.plot(ts, mat[:, k], color="tab:blue", lw=0.4)
    ax.plot(ts, mat[:, -1], color="tab:red", lw=1.5, label="smallest |lambda| (goes to 0)")
    ax.plot([], [], color="tab:blue", label=f"the other {mat.shape[1] - 1} |lambda_i|")
    ax.axhline(0.2, color="gray", ls="--", lw=0.8, label="|k_f - k_l| = 0.2")
    ax.axhline(1.0, color="k", ls=":", lw=0.8, label="1: the stability bound")
    for t_iter in (1.2, 2.4):
        ax.axvline(quote(fig, ax, "x", t_iter / 240, f"T at T_iter = {t_iter} s"), color="gray", lw=0.6)
    ax.set_xlabel("waypoint duration T = T_iter / 240 [s]")
    ax.set_ylabel("|lambda_i| [-]")
    ax.set_ylim(0, 1.1)
    ax.grid(alpha=0.3)
    legend_right(ax)
    ax.set_title("All eigenvalues of the 240-waypoint system, k_f = 0.8, k_l = 1 (thesis Figure 3.7)", fontsize=10)
    return (fig, "Reproduces Figure 3.7 with T = T_iter / 240 on the x axis. The 240 moduli approach 0.2 from "
            "above (0.2059 at T_iter = 1.2 s, 0.20016 at 2.4 s: the vertical lines).", "fig3_7.csv")


def regions(folder):
    fig, all_axes = figure(1, 4, figsize=(20, 5.4), gridspec_kw={"width_ratios": [1, 1, 1, 1.1]})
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
        im = ax.pcolormesh(kf, kl, np.minimum(rho, 2.0), shading="nearest", cmap="viridis", vmin=0, vmax=2)
        kk = np.array(kf)

        def draw(a, size):
            a.contour(kf, kl, rho, levels=[1.0], colors="white", linewidths=1.2)
            a.plot(kk, kk + 1, "w--", lw=1)
            a.plot(kk, kk - 1, "w--", lw=1)
            for sign, colour in ((1, "red"), (-1, "cyan")):
                ys, xs = np.nonzero(wrong == sign)
                a.scatter([kf[x] for x in xs], [kl[y] for y in ys], s=size, c=colour, marker="s", linewidths=0)

        draw(ax, 3)
        ax.set_xlim(kf[0], kf[-1])
        ax.set_ylim(kl[0], kl[-1])
        ax.set_title(f"T_iter = {t} s, n = 240: of {meta['cells']} cells,\n{meta['false_stable_cells']} stable by the "
                     f"rule but not (red),\n{meta['false_unstable_cells']} the reverse (cyan)", fontsize=9)
        ax.set_xlabel("k_f [-]")
        if ax is not axes[0]:
            ax.sharey(axes[0])
        # zoomed inset: the wrongly accepted cells along k_l = k_f + 1, around their middle
        ys, xs = np.nonzero(wrong > 0)
        if len(xs):
            cx = kf[int(np.median(xs))]
            cy = cx + 1.0
            inset = ax.inset_axes([0.52, 0.05, 0.44, 0.36])
            inset.pcolormesh(kf, kl, np.minimum(rho, 2.0), shading="nearest", cmap="viridis", vmin=0, vmax=2)
            draw(inset, 30)
            inset.set_xlim(cx - 0.06, cx + 0.06)
            inset.set_ylim(cy - 0.06, cy + 0.06)
            inset.tick_params(labelsize=6, colors="white")
            inset.set_title("zoom on k_l = k_f + 1", fontsize=7, color="white", pad=2)
            ax.indicate_inset_zoom(inset, edgecolor="white")
        summary.append((t, meta))
        # exact upper end of the stable k_l interval per k_f (theta route), minus the rule's k_f + 1
        pts = [(r["kf"], r["stable_kl"][0][1] - (r["kf"] + 1.0)) for r in meta.get("rows", []) if r["stable_kl"]]
        zoom.plot([p[0] for p in pts], [p[1] for p in pts], label=f"T_iter = {t} s")
    axes[0].set_ylabel("k_l [-]")
    handles = [plt.Line2D([], [], color="k", lw=1.2, label="rho = 1 (white on the maps)"),
               plt.Line2D([], [], color="k", ls="--", lw=1, label="the rule's |k_f - k_l| = 1 (white dashed)"),
               plt.Line2D([], [], color="red", marker="s", ls="", label="rule: stable, true: unstable"),
               plt.Line2D([], [], color="cyan", marker="s", ls="", label="rule: unstable, true: stable")]
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.4, -0.06), ncol=4, fontsize=9)
    zoom.axhline(0.0, color="k", lw=0.8)
    zoom.set_xlabel("k_f [-]")
    zoom.set_ylabel("true upper k_l limit - (k_f + 1) [-]")
    zoom.set_title("below 0: the rule accepts unstable gains")
    zoom.grid(alpha=0.3)
    legend_above(zoom, ncol=3)
    fig.colorbar(im, ax=list(axes), label="spectral radius rho [-] (clipped at 2)")
    fig.suptitle("Stability maps of the 240-waypoint system: rho(A) < 1 inside the white contour; dashed: the "
                 "rule |k_f - k_l| < 1 (3.39)", y=1.04)
    caption = ("The (k_f, k_l) stability map of the 240-waypoint system at T_iter = 1.2, 1.8 and 2.4 s (grid 0.01) "
               "with the rule |k_f - k_l| < 1 drawn over it. Each title counts the grid's cells where the rule and "
               "the spectral radius disagree: red cells, the rule accepts gains whose spectral radius is >= 1 (a thin "
               "band just below k_l = k_f + 1); cyan, the reverse. At 1.8 and 2.4 s the band is narrower than a "
               "pixel of the map: the insets zoom onto it, and the right panel draws the exact distance of the "
               "stable edge from k_f + 1. " +
               "; ".join(f"T_iter = {t} s: exact wrongly accepted area {m.get('area_rule_only', 0):.4f}"
                         for t, m in summary) + ".")
    return fig, caption, "region_240_1.2.csv"


def previous_iteration(folder):
    rows = read_csv(folder, "sim_fig3_2.csv")
    t = np.array([float(r["t"]) for r in rows])
    dv = np.array([float(r["v_m_y"]) - float(r["v_d_y"]) for r in rows])
    dx = np.array([float(r["xi_y"]) - float(r["xi_d_y"]) for r in rows])
    fig, ax = figure(figsize=(9, 4))
    ax.plot(t, dv, "tab:red", lw=1, label="v_m - v_d")
    ax.plot(t, dx, "tab:blue", lw=1, label="xi - xi_d")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("lateral deviation [m]")
    ax.grid(alpha=0.3)
    legend_right(ax)
    ax.set_title("Learning from the previous iteration (3.16)-(3.19), 30 N lateral push (thesis Figure 3.2)",
                 fontsize=10)
    return (fig, "Reproduces Figure 3.2: the deviations grow from iteration to iteration when the VRP is learned "
            "from the previous iteration.", "sim_fig3_2.csv")


def trajectories(folder):
    fig, axes = figure(2, 1, figsize=(10, 6.4), sharex=True)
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
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.5, 0.95), ncol=3,
               fontsize=9)
    axes[1].set_xlabel("t [s]")
    fig.suptitle("Point mass, straight walk T_SS 0.9 s, T_DS 0.3 s, 0.15 m steps, 30 N lateral push "
                 "(thesis Figure 4.2)")
    fig.subplots_adjust(top=0.86)
    return (fig, "Counterpart of Figure 4.2 on the point mass (the thesis used OpenHRP with modified link masses; "
            "here a 30 N lateral push): the measured VRP returns to the desired one from the second iteration on.",
            "sim_fig4_2_on.csv")


def iteration_errors(folder, name, title, ylabel="average measured VRP error e_m,i (3.14) [mm]"):
    runs = defaultdict(list)
    for r in read_csv(folder, name):
        runs[r["run"]].append((int(r["iteration"]), 1e3 * float(r["e_m"])))
    fig, ax = figure(figsize=(9, 4.2))
    for label, pts in runs.items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=label)
    ax.set_xlabel("iteration i")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    legend_right(ax)
    ax.set_title(title, fontsize=10)
    return fig


def figure44(folder):
    fig = iteration_errors(folder, "sim_fig4_4.csv", "Constant versus varying k_f with non-repetitive touchdown "
                           "impulses (thesis Figures 4.3, 4.4)")
    return (fig, "Counterpart of Figures 4.3/4.4: 30 N push plus random touchdown impulses (2 N s). In the point "
            "mass the constant k_f = 1 does not drift; forgetting in DS leaves a residual error.", "sim_fig4_4.csv")


def figure45(folder):
    fig = iteration_errors(folder, "sim_fig4_5.csv", "Average measured VRP error per iteration for k_l = 0.4 ... "
                           "1.4, k_f = 1 / 0.5 (thesis Figure 4.5)")
    return (fig, "Counterpart of Figure 4.5: higher k_l converges faster, but here the final error decreases with "
            "k_l and k_l = 1.4 does not diverge (rho = 0.90).", "sim_fig4_5.csv")


def prelearning(folder):
    """Figure 4.6 analog: e_m per iteration without / with pre-learning, and the predicted Delta V."""
    runs = defaultdict(list)
    for r in read_csv(folder, "prelearn_fig4_6.csv"):
        runs[r["run"]].append((int(r["iteration"]), 1e3 * float(r["e_m"])))
    series = defaultdict(list)
    for r in read_csv(folder, "prelearn_delta_v.csv"):
        series[r["series"]].append((float(r["t"]), 1e3 * float(r["sagittal"]), 1e3 * float(r["lateral"])))
    fig, axes = figure(1, 3, figsize=(18, 4.6))
    for label, pts in runs.items():
        axes[0].plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=label)
    axes[0].set_xlabel("iteration i")
    axes[0].set_ylabel("2-D average measured VRP error e_m,i (3.14) [mm]")
    axes[0].set_title("T_SS 0.7 s, T_DS 0.2 s, k_l 0.4, k_f 1 / 0.5 (thesis Figure 4.6)", fontsize=9)
    axes[0].legend(loc="upper right", fontsize=9)
    spikes = []
    for k, name in ((1, "sagittal"), (2, "lateral")):
        ax = axes[k]
        for label, pts in series.items():
            style = dict(lw=2.2, color="k", zorder=5) if label == "prediction" else dict(lw=0.9, alpha=0.7)
            ax.plot([p[0] for p in pts], [p[k] for p in pts], label=label, **style)
        # The range of the bulk of the prediction: the short spikes at the steps' touchdowns (up to
        # about 150 mm in the prediction and its neighbours alike) are cut, else they set the range
        # and hide the 10-20 mm the prediction compensates between them.
        every = np.array([p[k] for pts in series.values() for p in pts])
        half = 1.5 * np.percentile(np.abs(every), 97)
        ax.set_ylim(-half, half)
        if np.max(np.abs(every)) > half:
            ax.oilc_clipped = "the short spikes at touchdown"
            spikes.append(name)
        ax.set_xlabel("t in the iteration [s] (each walk on its own timing)")
        ax.set_ylabel(f"{name} Delta V [mm]")
        ax.set_title(f"{name}: prediction (3.10) for the fast walk and its neighbours", fontsize=9)
    fig.legend(*axes[1].get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.64, 0.02), ncol=2,
               fontsize=9)
    for ax in axes:
        ax.grid(alpha=0.3)
    np_run, p_run = list(runs.values())[0], list(runs.values())[1]
    for run in (np_run, p_run):
        for p in (run[0], run[1], run[-1]):
            quote(fig, axes[0], "y", p[1], "e_m of a quoted iteration")
    lifted = "; ".join(f"{r['run']}, iteration {r['iteration']}: {1e3 * float(r['simulated_e_m_lateral']):.2f} mm "
                       f"simulated, {1e3 * float(r['lifted_e_m_lateral']):.2f} mm lifted model"
                       for r in read_csv(folder, "prelearn_lifted.csv"))
    clipped = (" The " + " and ".join(spikes) + " panels show the bulk of the curves (1.5 times their 97th "
               "percentile of |Delta V|): the short spikes at the steps' touchdowns run off them, which would "
               "otherwise set the range and hide the 10-20 mm compensated between them." if spikes else "")
    caption = ("Counterpart of Figure 4.6: a database of the 12 walks of Table A.2 (k_l,sa = 1, k_l,la = 0.5, "
               "k_f = 1 / 0.5) learned under the same repetitive errors as the fast test walk (30 N lateral push, "
               "10 mm CoP offsets, 3 N s touchdown impulses, 5 % mass error). Iteration 0: "
               f"{p_run[0][1]:.2f} mm with pre-learning vs {np_run[0][1]:.2f} mm without; iteration 1: "
               f"{p_run[1][1]:.2f} vs {np_run[1][1]:.2f} mm; last: {p_run[-1][1]:.2f} vs {np_run[-1][1]:.2f} mm. "
               "The third run uses (3.7) and (3.9) as printed (Sigma, index ratio). Right: the phase-aligned "
               "prediction (black) and the samples it weights (time axes of their own walks)." + clipped +
               " Under the 30 N push alone (the lifted model's constant disturbance), the iteration map from the "
               "initial list predicts the lateral error of iterations 0 and 1: " + lifted + ".")
    return fig, caption, "prelearn_fig4_6.csv"


def humanoid_trajectories(folder):
    fig, axes = figure(2, 2, figsize=(12, 6.4), sharex=True)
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
    fig.legend(*axes[0][0].get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.5, 0.95), ncol=3,
               fontsize=9)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("Atlas in DART, Table A.1's mass errors: T_SS 0.9 s, T_DS 0.3 s, 0.15 m steps (thesis Figure 4.2)")
    fig.subplots_adjust(top=0.86)
    return (fig, "Figure 4.2 on the humanoid: the VRP the force sensors measure (2.16) against the desired one, "
            "without and with learning.", "humanoid_fig4_2_on.csv")


def humanoid_figure44(folder):
    fig = iteration_errors(folder, "humanoid_fig4_4.csv", "Atlas: constant versus varying k_f (thesis Figure 4.4)")
    return (fig, "Figure 4.4 on the humanoid: the average measured VRP error per iteration without learning, with a "
            "constant k_f = 1 and with k_f = 0.5 in DS (k_l = 1).", "humanoid_fig4_4.csv")


def humanoid_figure45(folder):
    fig = iteration_errors(folder, "humanoid_fig4_5.csv",
                           "Atlas: the average measured VRP error for several k_l, k_f = 1 / 0.5 (thesis Figure 4.5)")
    return fig, "Figure 4.5 on the humanoid.", "humanoid_fig4_5.csv"


def humanoid_predictions(folder):
    rows = read_csv(folder, "humanoid_predictions.csv")
    fig, ax = figure(figsize=(6.5, 5.5))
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
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("measured rate on the humanoid [per iteration]")
    ax.set_ylabel("predicted spectral radius [-]")
    ax.grid(alpha=0.3)
    ax.set_title("oilc validate over gain pairs")
    legend_above(ax, ncol=1)
    return (fig, "The learning rate the humanoid shows (the decay of the iteration-to-iteration change of the "
            "learned offsets, docs/validation.md) against the spectral radius of the thesis's model and of the "
            "mismatch model fitted from the first 3 iterations of the same walk's log.", "humanoid_predictions.csv")


def humanoid_table(folder):
    rows = read_csv(folder, "humanoid_predictions.csv")
    table = ["<table><tr><th>k_f SS/DS</th><th>k_l</th><th>measured</th><th>nominal</th><th>fitted</th>"
             "<th>sampled (every mode)</th><th>robust worst</th><th>kappa</th><th>force scale h</th></tr>"]
    for r in rows:
        def f(key, digits=4):
            return f"{float(r[key]):.{digits}f}" if r[key] else "not resolved"
        table.append(f"<tr><td>{r['kf_ss']}/{r['kf_ds']}</td><td>{r['kl']}</td><td>{f('measured')}</td>"
                     f"<td>{f('nominal')}</td><td>{f('fitted')}</td><td>{f('fitted_sampled')}</td>"
                     f"<td>{f('robust')}</td><td>{f('kappa')}</td><td>{f('force_scale')}</td></tr>")
    table.append("</table>")
    return "".join(table)


def humanoid_claims(folder):
    claims = read_json(folder, "humanoid_claims.json")
    return ["<p>Atlas (DART's atlas_v3_no_head.urdf) in DART at 1 kHz, its link masses redistributed as in "
            "Table A.1 at constant total mass, under the toolkit's whole-body torque controller; the learner "
            "and the DCM controller are the point mass's. Claims judged on it (<code>oilc claims --plant "
            "humanoid</code>):</p>", claims_table(claims)]


ERROR_UNITS = {"mass_error": "true / model mass - 1 [-]", "height_error": "CoM height error [m]",
               "actuation_lag": "actuation lag [s]", "delay_samples": "delay [ms at 1 kHz]"}
GAIN_LABELS = {"toro": "TORO (k_l,sa 1, k_l,la 0.5, k_f 1 / 0.5)", "section-4.1": "Section 4.1 (k_f = k_l = 1)"}


def robustness(folder):
    """rho of the thesis's gains against each plant error alone (both error signals), the
    tolerances of robust_tolerance.csv marked where rho reaches 1."""
    rows = read_csv(folder, "robust_sensitivity.csv")
    limits = read_csv(folder, "robust_tolerance.csv")
    fig, axes = figure(1, 4, figsize=(19, 4.6))
    series = defaultdict(list)
    for r in rows:
        series[(r["error"], r["gains"], r["mode"])].append((float(r["value"]), float(r["spectral_radius"])))
    colours = {"toro": "C0", "section-4.1": "C1"}
    modes = {"measured": dict(ls="-", marker="o", ms=3.5), "commanded": dict(ls="--", marker="^", ms=4)}
    for ax, error in zip(axes, ERROR_UNITS):
        top = 1.1
        for gains, colour in colours.items():
            for mode, style in modes.items():
                pts = sorted(series[(error, gains, mode)])
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, lw=1.4, **style,
                        label=f"{GAIN_LABELS[gains]}, {mode} error")
                top = max(top, max(p[1] for p in pts))
        ax.axhline(1.0, color="k", lw=0.8)
        for lim in limits:
            if lim["error"] != error or lim["within_range"] != "1":
                continue
            value = float(lim["limit"])
            marker = "o" if lim["mode"] == "measured" else "^"
            # rho reaches 1 at a continuous error's limit; the delay's is the first unstable delay,
            # marked on its curve
            pts = sorted(series[(error, lim["gains"], lim["mode"])])
            level = np.interp(value, [p[0] for p in pts], [p[1] for p in pts]) if error == "delay_samples" else 1.0
            ax.plot(quote(fig, ax, "x", value, f"{lim['gains']} {lim['mode']} tolerance of {error}"), level,
                    marker=marker, ms=10, mfc="none", mec=colours[lim["gains"]], mew=1.6, ls="")
        values = [p[0] for k, pts in series.items() if k[0] == error for p in pts]
        ax.set_xlim(min(values), max(values))
        ax.set_ylim(0, 1.05 * top)
        ax.set_xlabel(ERROR_UNITS[error])
        ax.set_ylabel("spectral radius rho [-]")
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="o", ms=9, mfc="none", mec="0.3", ls=""))
    labels.append("the tolerance of the table above: rho reaches 1 (delay: the first unstable one)")
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=9, handlelength=4)
    fig.suptitle("The thesis's gains on a robot that is not the model: rho against each plant error alone "
                 "(n = 240, T_iter = 2.4 s)", y=1.08)
    mass = [lim for lim in limits if lim["error"] == "mass_error" and lim["within_range"] == "1"]
    caption = ("The two gain sets of the thesis (TORO: k_l,sa = 1, k_l,la = 0.5, k_f = 1 / 0.5; Section 4.1: "
               "k_f = k_l = 1) against one plant error at a time, in continuous time (the delay in the 1 kHz loop), "
               "for measured- (solid, circles) and commanded-error (dashed, triangles) learning; the open markers "
               "are the tolerances of the table above (rho = 1; for the delay the first unstable delay)" +
               "".join(f" (mass: {lim['gains']}, {lim['mode']} error, {float(lim['limit']):.3g})" for lim in mass) +
               ". The mass axis spans the key's whole range, the lag and the delay axes reach past every tolerance.")
    return fig, caption, "robust_sensitivity.csv"


def tolerance_table(folder):
    rows = read_csv(folder, "robust_tolerance.csv")
    out = ["<table><tr><th>gains</th><th>error signal</th><th>error</th><th>direction</th>"
           "<th>tolerated: rho reaches 1 at (continuous errors) / first unstable delay</th></tr>"]
    for r in rows:
        if r["within_range"] != "1":
            limit = f"stable to the end of the key's range ({r['limit']})"
        elif r["error"] == "delay_samples":
            limit = f"first unstable: {r['limit']} samples ({int(r['limit']) - 1} tolerated)"
        else:
            limit = r["limit"]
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
    rho = np.full((len(kl), len(kf)), np.nan)
    for r in rows:
        rho[kl.index(float(r["kl"])), kf.index(float(r["kf"]))] = float(r["worst_spectral_radius"])
    fig, ax = figure(figsize=(7.2, 5.4))
    im = ax.pcolormesh(kf, kl, np.minimum(rho, 2.0), shading="nearest", cmap="viridis", vmin=0, vmax=2)
    # rho = 1 on the grid, closed along the edges of the map where the stable set meets them: the
    # padding with a value > 1 around the grid makes matplotlib close the contour there.
    dkf, dkl = kf[1] - kf[0], kl[1] - kl[0]
    pad = np.pad(rho, 1, constant_values=2.0)
    pkf = np.concatenate([[kf[0] - 0.5 * dkf], kf, [kf[-1] + 0.5 * dkf]])
    pkl = np.concatenate([[kl[0] - 0.5 * dkl], kl, [kl[-1] + 0.5 * dkl]])
    cs = ax.contour(pkf, pkl, pad, levels=[1.0], colors="white", linewidths=1.6)
    ax.set_xlim(pkf[0], pkf[-1])
    ax.set_ylim(pkl[0], pkl[-1])
    ax.set_xlabel("k_f [-]")
    ax.set_ylabel("k_l [-]")
    box = meta["uncertainty"]
    ax.set_title("worst rho over mass_error %s, height_error %s m, actuation_lag %s s" % (
        box["mass_error"], box["height_error"], box["actuation_lag"]), fontsize=8)
    handles = [plt.Line2D([], [], color="white", lw=1.6, label="rho = 1: every plant of the box converges inside")]
    leg = ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.06), fontsize=8, facecolor="0.6")
    leg.get_frame().set_edgecolor("0.4")
    fig.colorbar(im, ax=ax, label="worst-case spectral radius [-] (clipped at 2)")
    closed = all(np.allclose(p.vertices[0], p.vertices[-1]) for c in cs.collections for p in c.get_paths())
    edges = [name for name, cells in (("k_f = %g" % kf[0], rho[:, 0]), ("k_f = %g" % kf[-1], rho[:, -1]),
                                      ("k_l = %g" % kl[0], rho[0, :]), ("k_l = %g" % kl[-1], rho[-1, :]))
             if np.any(cells < 1.0)]
    along = (f"; where the stable cells reach the map's edge ({', '.join(edges)}) it runs along that edge, the "
             "end of the grid, not of the stable set" if edges else "")
    caption = (f"Robust (k_f, k_l) map at n = 240, T_iter = 2.4 s: every cell holds the worst spectral radius over "
               f"the uncertainty box (oilc region --robust) on a {len(kf)} x {len(kl)} grid (k_f {meta['kf']['text']}, "
               f"k_l {meta['kl']['text']}); the white curve is the contour rho = 1 of that grid (matplotlib's, "
               f"interpolated between the cells{', closed' if closed else ''}{along}). Inside it every plant in the "
               "box converges.")
    return fig, caption, "robust_region_2.4.csv"


def noise(folder):
    """Predicted stationary RMS of u = v_l - v_d and v_c - v_d over k_l, with the Monte Carlo."""
    rows = read_csv(folder, "noise_vs_kl.csv")
    meta = read_json(folder, "noise_vs_kl.csv.json")["parameters"]
    fig, axes = figure(1, 2, figsize=(12, 4.6), sharey=True)
    for ax, mode in zip(axes, ["measured", "commanded"]):
        rs = sorted((r for r in rows if r["mode"] == mode), key=lambda r: float(r["kl"]))
        kl = np.array([float(r["kl"]) for r in rs])
        for key, lo, hi, colour, label in [("offset", "mc_lo", "mc_hi", "C0", "learned offset u = v_l - v_d"),
                                           ("commanded", "mc_commanded_lo", "mc_commanded_hi", "C1",
                                            "commanded VRP error v_c - v_d")]:
            pred = np.array([float(r[f"predicted_rms_{key}"]) for r in rs]) * 1e3
            mc = np.array([float(r[f"mc_rms_{key}"]) for r in rs]) * 1e3
            err = np.array([[float(r[f"mc_rms_{key}"]) - float(r[lo]), float(r[hi]) - float(r[f"mc_rms_{key}"])]
                            for r in rs]).T * 1e3
            ax.plot(kl, pred, colour + "-", label=f"{label}: Lyapunov prediction")
            ax.errorbar(kl, mc, yerr=err, fmt=colour + "o", ms=4, capsize=3,
                        label=f"{label}: Monte Carlo ({meta['seeds']} seeds, 95 % interval)")
        asym = np.array([float(r["asymptote_rms_offset"]) for r in rs]) * 1e3
        ax.plot(kl, asym, "k:", label="u without plant error, for a long iteration: "
                "$k_l\\,\\sigma / \\sqrt{1 - (k_f - k_l)^2}$")
        ax.set_xlabel("learning gain k_l [-]")
        ax.set_title(f"{mode}-error learning")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("stationary RMS [mm]")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.5, 0.02), ncol=2,
               fontsize=9)
    fig.suptitle(f"Error-signal noise sigma = {meta['sigma'] * 1e3:g} mm: what k_l feeds into the next iteration "
                 f"(k_f = {meta['kf']:g}, n = {meta['waypoints']}, T_iter = {meta['t_iter']} s, "
                 f"{meta['mass_error'] * 100:g} % mass error, {meta['dt_s'] * 1e3:g} ms loop)")
    return (fig, "Noise against k_l: the stationary RMS of the learned offset and of the commanded VRP error under a "
            "white noise on the learner's error signal, predicted by the Lyapunov equation of the sampled lifted "
            "model (lines) and measured in the closed-loop simulator (points, 95 % intervals). A larger k_l learns "
            "faster and feeds more noise into the next iteration (docs/noise.md). The dotted line is the offset's "
            "RMS without plant error once the DCM transient of an iteration has died out (e^{-T_iter/b} -> 0).",
            "noise_vs_kl.csv")


def front_of(x, y):
    """The points no other beats in both x and y (smaller is better in both)."""
    ok = np.isfinite(x) & np.isfinite(y)
    return np.array([ok[i] and not any(ok[j] and x[j] <= x[i] and y[j] <= y[i] and (x[j] < x[i] or y[j] < y[i])
                                       for j in range(len(x))) for i in range(len(x))])


def pareto(folder):
    """The front of convergence against noise over k_l, the thesis's gains marked."""
    rows = [r for r in read_csv(folder, "pareto_front.csv") if r["converges"] == "1"]
    meta = read_json(folder, "pareto_front.csv.json")
    sigma = meta["noise_sigma"]
    kl = np.array([float(r["kl"]) for r in rows])
    rms = np.array([float(r["stochastic_rms"]) for r in rows]) / sigma
    rho = np.array([float(r["worst_spectral_radius"]) for r in rows])
    its = np.array([float(r["iterations_to_10x"]) if r["iterations_to_10x"] else np.nan for r in rows])
    fig, axes = figure(1, 2, figsize=(12, 4.8))
    for ax, y, label, what in [(axes[0], rho, "worst-case spectral radius rho [-]", "worst rho"),
                               (axes[1], its, "iterations to reduce a repetitive error 10-fold",
                                "iterations to 10x")]:
        # The front of this panel's two numbers (for rho the CSV's on_front, recomputed alike).
        front = front_of(rms, y)
        ax.scatter(rms[~front], y[~front], c="0.6", s=14, label=f"dominated in noise and {what}")
        order = np.argsort(rms[front])
        ax.plot(rms[front][order], y[front][order], "C0o-", ms=4, label=f"Pareto front: noise against {what}")
        for k, v, yy in zip(kl, rms, y):
            if abs(round(k / 0.25) * 0.25 - k) < 1e-9 and np.isfinite(yy):
                ax.annotate(f"k_l {k:g}", (v, yy), textcoords="offset points", xytext=(4, 4), fontsize=7)
        for t, marker in zip(meta["thesis_gains"], ["*", "P"]):
            value = t["worst_spectral_radius"] if y is rho else t["iterations_to_10x"]
            ax.plot(t["stochastic_rms"] / sigma, value, "C3" + marker, ms=13, ls="",
                    label=f"{t['label']}: k_l = {t['kl']:g}")
        ax.set_xlabel("stationary RMS of v_m - v_d per unit noise sigma [m/m]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
        legend_above(ax, ncol=2, fontsize=8)
    axes[1].set_yscale("log")
    axes[1].yaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1, 2, 5)))
    axes[1].yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    axes[1].yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    fig.suptitle(f"Choosing k_l by the trade-off: k_f = {meta['model']['kf_ss']:g} (SS) / {meta['model']['kf_ds']:g} "
                 f"(DS), {meta['model']['mode']}-error learning, n = {meta['model']['waypoints']}, "
                 f"T_iter = {meta['t_iter'][0]:g} s", y=1.08)
    return (fig, "Choosing k_l by the trade-off (docs/gain-selection.md): every k_l of the grid scored by its "
            "worst-case spectral radius (left) or its iterations to reduce a repetitive error 10-fold (right) "
            "against the stationary RMS of v_m - v_d it lets through from a white noise on the learner's error "
            "signal (the numbers of oilc check, oilc eig and oilc noise). Blue: in each panel, the gains no other "
            "beats in both of its numbers (the left panel's front is the CSV's on_front); grey: the gains another "
            "beats in both; red: the thesis's TORO gains; labels: k_l. Above k_l = (k_f,SS + k_f,DS) / 2 both get "
            "worse.", "pareto_front.csv")


def q_filter(folder):
    """What the Q-filter buys (worst-case rho over a plant box) and costs (nominal rho, residual, noise)."""
    rows = sorted(read_csv(folder, "q_filter.csv"), key=lambda r: float(r["smoothing_ms"]))
    meta = read_json(folder, "q_filter.csv.json")["parameters"]
    tau = np.array([float(r["smoothing_ms"]) for r in rows])
    col = lambda key: np.array([float(r[key]) for r in rows])  # noqa: E731
    fig, axes = figure(1, 3, figsize=(17, 4.6))
    box = meta["box"]
    ax = axes[0]
    ax.plot(tau, col("worst_spectral_radius"), "C3o-",
            label=f"buys: worst rho over mass_error {box['mass_error']}, actuation_lag {box['actuation_lag']} s")
    ax.plot(tau, col("nominal_spectral_radius"), "C0s-",
            label=f"costs: nominal rho, k_f = {meta['kf_ss']:g} / {meta['kf_ds']:g}, k_l = {meta['kl']:g}")
    ax.plot(tau, col("nominal_spectral_radius_section41"), "C7^--",
            label=f"nominal rho, k_f = k_l = {meta['section41_kl']:g} (Section 4.1)")
    ax.axhline(1.0, color="k", lw=0.6, ls=":", label="1: the stability bound")
    ax.set_ylim(0, 1.1)
    ax.set_ylabel("spectral radius rho [-]")
    ax.set_title("convergence (from 0: the distance to 1 is the margin)", fontsize=9)
    ax.grid(alpha=0.3)
    legend_above(ax, ncol=1, fontsize=7)
    ax = axes[1]
    ax.plot(tau, col("repetitive_residual") * 1e3, "C1o-", label="repetitive residual mean |E(v_m - v_d)|")
    ax.set_ylabel("repetitive residual [mm]")
    ax.set_ylim(0, 1.1 * max(col("repetitive_residual") * 1e3))
    ax.set_title(f"{meta['push_force_lateral']:g} N lateral push", fontsize=9)
    ax.grid(alpha=0.3)
    legend_above(ax, ncol=1, fontsize=7)
    ax = axes[2]
    ax.plot(tau, col("stochastic_rms") * 1e3, "C2s-", label="stochastic RMS of v_m - v_d")
    ax.plot(tau, col("rms_offset") * 1e3, "C4^--", label="stochastic RMS of the learned offset u = v_l - v_d")
    ax.set_ylabel("stationary RMS [mm]")
    ax.set_ylim(0, 1.1 * max(max(col("stochastic_rms")), max(col("rms_offset"))) * 1e3)
    ax.set_title(f"sigma = {meta['noise_sigma'] * 1e3:g} mm error-signal noise, {meta['noise_mass_error'] * 100:g} "
                 f"% mass error, {meta['noise_sample_time'] * 1e3:g} ms loop", fontsize=9)
    ax.grid(alpha=0.3)
    legend_above(ax, ncol=1, fontsize=7)
    for a in axes:
        a.set_xticks(tau, [f"{t:g}\n(w = {r['q_filter']})" for t, r in zip(tau, rows)])
        a.set_xlabel("Q-filter smoothing time dt_ILC sqrt(w/2) [ms]")
    fig.suptitle(f"The Q-filter: what it buys and what it costs (n = {meta['waypoints']}, dt_ILC = "
                 f"{meta['dt_ilc'] * 1e3:g} ms, T_iter = {meta['t_iter']:g} s, {meta['mode']}-error learning)",
                 y=1.12)
    return (fig, "The Q-filter (docs/lifted-model.md) over its smoothing time dt_ILC sqrt(w/2), the figure that "
            "stays fixed when dt_ILC is refined. Left: what it buys, the worst spectral radius over a box of plant "
            "errors (as oilc robust searches it), against what it costs in convergence on the nominal plant (oilc "
            "eig); at k_f = k_l = 1 the filter stops the alternating offset profile from being learned away. Middle: "
            "the repetitive residual under a push; right: the stochastic RMS of oilc noise under error-signal noise. "
            "Each quantity has an axis of its own, from 0.", "q_filter.csv")


FREQUENCY_CASES = [("frequency_kl0.5", "C0-"), ("frequency_kl1", "C7-"), ("frequency_kl1.4", "C1-"),
                   ("frequency_kl1.8", "C3-"), ("frequency_kl0.5_mismatch", "C0--"), ("frequency_kl1_mismatch", "C7--")]


def frequency(folder):
    """|H(e^{i theta})| over frequency and the Nyquist curve of H, with the unit level / circle."""
    fig, axes = figure(1, 2, figsize=(13, 5.2))
    corner = None
    for stem, style in FREQUENCY_CASES:
        rows = read_csv(folder, stem + ".csv")
        meta = read_json(folder, stem + ".csv.json")
        p = meta["parameters"]
        f = np.array([float(r["frequency_hz"]) for r in rows])
        mag = np.array([float(r["magnitude"]) for r in rows])
        re = np.array([float(r["re"]) for r in rows])
        im = np.array([float(r["im"]) for r in rows])
        plant = ""
        if "mismatch" in stem:
            corner = p["plant"] if "plant" in p else p
            plant = f" (mass_error {corner['mass_error']:+g}, lag {corner['actuation_lag'] * 1e3:g} ms)"
        label = (f"k_f = {p['kf_ss']:g}, k_l = {p['kl_lateral']:g}{plant}: max |H| "
                 f"{quote(fig, axes[0], 'y', meta['max_gain'], 'max |H|'):.4f}, rho {meta['spectral_radius']:.4f}")
        colour, ls = style[:2], style[2:]
        point = np.ptp(re) < 0.01 and np.ptp(im) < 0.01  # a constant H: a point of the Nyquist plane
        zero = point and np.max(mag) < 0.01
        # |H| = 0 (k_f = k_l = 1 on the nominal plant): drawn thick with markers, the axis below it
        axes[0].plot(f[f > 0], mag[f > 0], color=colour, ls=ls, lw=3 if zero else 1.4, label=label,
                     marker="o" if zero else None, ms=4, markevery=0.1)
        axes[1].plot(re, im, color=colour, ls=ls, lw=1.4, marker="o" if point else None, ms=8 if zero else 5,
                     markevery=[0], label=label)
        axes[1].plot(re, -im, color=colour, ls=ls, lw=0.6, alpha=0.5)  # theta < 0: the conjugate
    axes[0].axhline(1.0, color="k", lw=0.8, ls=":", label="|H| = 1: the small-gain certificate's bound")
    axes[0].set_xlabel("frequency along the walk f = theta / (2 pi dt_ILC) [Hz]")
    axes[0].set_ylabel("|H(e^{i theta})| [-]")
    axes[0].set_xscale("log")
    axes[0].set_ylim(-0.04, 1.1)
    axes[0].grid(alpha=0.3)
    t = np.linspace(0, 2 * np.pi, 400)
    axes[1].plot(np.cos(t), np.sin(t), "k:", lw=0.8, label="unit circle")
    axes[1].plot([1], [0], "k+", ms=8, label="the point 1")
    axes[1].set_aspect("equal")
    axes[1].set_xlabel("Re H [-]")
    axes[1].set_ylabel("Im H [-]")
    axes[1].set_title("Nyquist curve of H (faint: negative frequencies; dots: a constant H)", fontsize=9)
    axes[1].grid(alpha=0.3)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.5, 0.02), ncol=2,
               fontsize=8)
    axes[1].legend(handles=axes[1].lines[-2:], loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle(f"The repetitive-control view: lambda^n = H(lambda), n = {p['waypoints']}, "
                 f"T_iter = {p['t_iter']:g} s (docs/frequency.md)")
    qbox = read_json(folder, "q_filter.csv.json")["parameters"]["box"]
    return (fig, "The repetitive-control view (docs/frequency.md): for constant gains the eigenvalues solve "
            "lambda^n = H(lambda); if |H| < 1 on the unit circle (and H is stable) every eigenvalue lies inside "
            "it. Left: |H| over frequency with the unit level; right: the Nyquist curve with the unit circle "
            "(the curves share the legend below). Solid: the nominal plant (k_f = k_l = 1 gives H = 0: the thick "
            "line on the axis, the dot at the origin); dashed: the heaviest, slowest corner (mass_error "
            f"{corner['mass_error']:g}, actuation_lag {corner['actuation_lag']:g} s) of the box of the Q-filter "
            f"figure and docs/lifted-model.md (mass_error {qbox['mass_error']}, actuation_lag "
            f"{qbox['actuation_lag']} s), where |H| peaks at the Nyquist frequency. The sidecars give the "
            "certificate and the exact rho beside it (oilc frequency).", "frequency_kl0.5.csv")

# The report's sections, one per chapter of the thesis (the humanoid's a subsection of Chapter 4),
# then what lies beyond the thesis: (key, title, introduction).
SUBSECTIONS = {"humanoid"}
SECTIONS = [
    ("ch3", "Chapter 3: the learning law, the lifted model and its stability",
     "<p>Figures of the thesis's Sections 3.1-3.3 regenerated from the lifted model, and the point-mass "
     "simulation of learning from the previous iteration.</p>"),
    ("ch4", "Chapter 4: the simulations",
     "<p>The thesis's Section 4.1 walks on the toolkit's point mass (the thesis used OpenHRP), then "
     "pre-learning (Section 3.1.3, Figure 4.6).</p>"),
    ("humanoid", "Section 4.1 on a humanoid: Atlas in DART", ""),
    ("beyond", "Beyond the thesis: robustness, noise and the choice of gains", ""),
]


def figure_list(folder):
    """(png, section, builder) of every figure, in the report's order: the thesis's. A builder
    returns (Figure, caption, data file); the figures are numbered in this order."""
    figs = [
        ("sim_fig3_2.png", "ch3", lambda: previous_iteration(folder)),
        ("fig3_4.png", "ch3", lambda: figure34(folder)),
        ("fig3_5.png", "ch3", lambda: figure35(folder)),
        ("fig3_6.png", "ch3", lambda: figure36(folder)),
        ("fig3_7.png", "ch3", lambda: figure37(folder)),
        ("fig3_8.png", "ch3", lambda: figure38(folder)),
        ("regions.png", "ch3", lambda: regions(folder)),
        ("sim_fig4_2.png", "ch4", lambda: trajectories(folder)),
        ("sim_fig4_4.png", "ch4", lambda: figure44(folder)),
        ("sim_fig4_5.png", "ch4", lambda: figure45(folder)),
        ("prelearn_fig4_6.png", "ch4", lambda: prelearning(folder)),
    ]
    if os.path.exists(os.path.join(folder, "humanoid_claims.json")):
        figs += [
            ("humanoid_fig4_2.png", "humanoid", lambda: humanoid_trajectories(folder)),
            ("humanoid_fig4_4.png", "humanoid", lambda: humanoid_figure44(folder)),
            ("humanoid_fig4_5.png", "humanoid", lambda: humanoid_figure45(folder)),
            ("humanoid_predictions.png", "humanoid", lambda: humanoid_predictions(folder)),
        ]
    figs += [
        ("robust_sensitivity.png", "beyond", lambda: robustness(folder)),
        ("robust_region.png", "beyond", lambda: robust_region(folder)),
        ("noise_vs_kl.png", "beyond", lambda: noise(folder)),
        ("pareto_front.png", "beyond", lambda: pareto(folder)),
        ("q_filter.png", "beyond", lambda: q_filter(folder)),
        ("frequency.png", "beyond", lambda: frequency(folder)),
    ]
    return figs


class Entry:
    """One figure of the report: its file, section, number, caption, data and the Figure itself."""

    def __init__(self, name, section, number, fig, caption, data):
        self.name, self.section, self.number = name, section, number
        self.fig, self.caption, self.data = fig, caption, data


def build_figures(folder, only=None):
    """Builds the report's figures (all, or those named in `only`) and returns their Entries,
    numbered in the report's order; the Figures stay open (tests/report_figures.py checks them)."""
    entries = []
    for number, (name, section, builder) in enumerate(figure_list(folder), start=1):
        if only and name not in only:
            continue
        fig, caption, data = builder()
        entries.append(Entry(name, section, number, fig, caption, data))
    if only and len(entries) != len(only):
        raise SystemExit(f"make_report: no figure named {sorted(set(only) - {e.name for e in entries})}")
    return entries


VERDICT_COLOUR = {"holds": "#d7f5d7", "approximately": "#fff3c4", "fails": "#f8d0d0",
                  "not reproduced": "#e4e4f4", "reproduced by a force-scale error": "#d7f5d7",
                  "reproduced by an actuation delay": "#d7f5d7", "larger error, no divergence": "#fff3c4"}


def claims_table(claims):
    out = ["<table><tr><th>thesis</th><th>claim</th><th>measured</th><th>criterion</th><th>verdict</th></tr>"]
    for c in claims:
        out.append(f"<tr><td>{html.escape(c['source'])}</td><td>{html.escape(c['statement'])}</td>"
                   f"<td>{html.escape(c['measured'])}<br><code>{html.escape(c['command'])}</code></td>"
                   f"<td>{html.escape(c['criterion'])}</td>"
                   f"<td style='background:{VERDICT_COLOUR.get(c['verdict'], '#fff')}'><b>"
                   f"{html.escape(c['verdict'])}</b></td></tr>")
    out.append("</table>")
    return "\n".join(out)  # a claim a line (tests/report_renders.sh counts them)


def figure_html(e):
    return (f"<figure id='figure-{e.number}'><img src='{e.name}' alt='{html.escape(e.name)}'><figcaption>"
            f"<b>Figure {e.number}.</b> {html.escape(e.caption)} Data: <a href='{e.data}'>{e.data}</a>."
            f"</figcaption></figure>")


def main(folder):
    claims = read_json(folder, "claims.json")
    entries = build_figures(folder)
    for e in entries:
        save(e.fig, folder, e.name)
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>oilc report</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
             "figure{margin:2em 0}img{max-width:100%}td,th{border:1px solid #bbb;padding:4px;vertical-align:top;"
             "font-size:0.9em}table{border-collapse:collapse}code{font-size:0.85em}</style></head><body>",
             "<h1>oilc: VRP-OILC analysis and verification report</h1>",
             "<p>The thesis's figures regenerated from the lifted model and the simulations that check them, in "
             "the thesis's order (one section per chapter), each claim against what the toolkit measured and the "
             "criterion that decides its verdict, and what lies beyond the thesis: robustness to plant errors, "
             "noise and the choice of gains. Every figure is drawn from the CSV beside it; every number below "
             "comes from <code>oilc report</code> and <code>oilc claims</code>.</p>",
             "<h2>Claims</h2>", claims_table(claims)]
    for key, title, intro in SECTIONS:
        mine = [e for e in entries if e.section == key]
        if not mine:
            continue
        level = 3 if key in SUBSECTIONS else 2
        parts.append(f"<h{level}>{html.escape(title)}</h{level}>")
        if intro:
            parts.append(intro)
        if key == "humanoid":
            parts.extend(humanoid_claims(folder))
        if key == "beyond":
            parts += ["<h3>What the thesis's gains tolerate</h3>",
                      "<p>How much of each plant error the thesis's gains tolerate alone (scan and bisection on "
                      "rho = 1; the delay in whole samples of the 1 kHz loop; from <code>oilc report</code>):</p>",
                      tolerance_table(folder)]
        for e in mine:
            parts.append(figure_html(e))
            if e.name == "humanoid_predictions.png":
                parts.append(humanoid_table(folder))
    parts.append("</body></html>")
    with open(os.path.join(folder, "index.html.tmp"), "w") as f:
        f.write("\n".join(parts))
    os.replace(os.path.join(folder, "index.html.tmp"), os.path.join(folder, "index.html"))
    print(f"make_report: wrote {os.path.join(folder, 'index.html')} with {len(entries)} figures")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "reports/out")
