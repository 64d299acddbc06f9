#!/usr/bin/python3
"""Checks every figure of the report by matplotlib's own API, on the Figure objects
reports/make_report.py builds (before it saves them):

- units: every axis that shows tick labels has a label with its unit in brackets ("[s]", "[-]"
  for a pure number), its own or that of the axis it shares (a column of panels labels the
  bottom one; an inset the axes it zooms into). The one exception: an axis that counts
  iterations ("iteration i", "iterations to ...") has no unit.
- legends: no legend's box (its window extent) covers a plotted data point of any axes of the
  figure: line vertices and the segments between them, scatter points, error bars, contours, and
  the whole extent of an image or colour mesh, each transformed to display coordinates and
  counted only where it is drawn (inside its axes).
- quoted values: every value a caption or title quotes that belongs on an axis (registered by
  make_report.py with the axis it is read on) and every annotation's point lies inside that
  axis's limits.
- no clipped data: every plotted point lies inside its axes' limits, unless the figure says why
  it clips (an axes' `oilc_clipped`, which the caption then states).

Usage: report_figures.py MAKE_REPORT_PY DIR [FIGURE...]   (DIR: the data of `oilc report`)
       report_figures.py --self-test MAKE_REPORT_PY DIR    (each check fails on a planted defect)
"""
import importlib.util
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.collections as mcoll  # noqa: E402
import matplotlib.image as mimage  # noqa: E402
import matplotlib.text as mtext  # noqa: E402
import numpy as np  # noqa: E402

UNIT = re.compile(r"\[[^\]]+\]")
COUNT = re.compile(r"^iterations?\b")


def load(path):
    spec = importlib.util.spec_from_file_location("make_report", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def shows_ticks(axis):
    return axis.get_visible() and any(t.get_visible() and t.get_text() for t in axis.get_ticklabels())


def parent_of(fig, ax):
    for other in fig.axes:
        if ax in getattr(other, "child_axes", []):
            return other
    return None


def label_of(fig, ax, which):
    """The label an axis is read by: its own, a shared sibling's, or its parent's (an inset)."""
    get = (lambda a: a.get_xlabel()) if which == "x" else (lambda a: a.get_ylabel())
    if get(ax):
        return get(ax)
    shared = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    for other in shared.get_siblings(ax):
        if get(other):
            return get(other)
    parent = parent_of(fig, ax)
    return label_of(fig, parent, which) if parent is not None else ""


def check_units(name, fig):
    bad = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if not shows_ticks(axis):
                continue
            label = label_of(fig, ax, which)
            if not (UNIT.search(label) or COUNT.match(label)):
                bad.append(f"{name}: {which} axis {label!r} (axes {ax.get_title()!r}) has no unit in brackets")
    return bad


def densify(pts, step=2.0):
    """The vertices of a drawn line and points every `step` pixels along its segments."""
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) < 2:
        return pts
    out = [pts]
    seg = np.diff(pts, axis=0)
    n = np.minimum(np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / step), 200).astype(int)
    for k in range(1, int(n.max(initial=1))):
        sel = n > k
        out.append(pts[:-1][sel] + seg[sel] * (k / n[sel])[:, None])
    return np.vstack(out)


def data_points(ax):
    """(display points, data points or None) of everything plotted in `ax`, clipped to the axes."""
    found = []
    for line in ax.lines:
        if not line.get_visible():
            continue
        xy = np.asarray(line.get_xydata(), float)
        disp = line.get_transform().transform(xy)
        joined = line.get_linestyle() not in ("None", "", " ", "none")
        found.append((densify(disp) if joined else disp, xy if line.get_transform().contains_branch(ax.transData)
                      else None))
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        if isinstance(coll, mcoll.QuadMesh):
            x0, x1, y0, y1 = *np.sort(ax.get_xlim()), *np.sort(ax.get_ylim())
            coords = coll.get_coordinates().reshape(-1, 2)
            lo, hi = coords.min(axis=0), coords.max(axis=0)
            corners = np.array([[max(lo[0], x0), max(lo[1], y0)], [min(hi[0], x1), min(hi[1], y1)]])
            found.append((area(ax.transData.transform(corners)), None))
            continue
        offsets = coll.get_offsets()
        if len(offsets) and not isinstance(coll, mcoll.LineCollection):
            disp = coll.get_offset_transform().transform(np.asarray(offsets, float))
            found.append((disp, np.asarray(offsets, float)))
        for path in coll.get_paths():
            verts = path.vertices
            if len(verts) == 0:
                continue
            disp = coll.get_transform().transform(verts)
            found.append((densify(disp), verts if coll.get_transform().contains_branch(ax.transData) else None))
    for image in ax.images:
        if isinstance(image, mimage.AxesImage) and image.get_visible():
            x0, x1, y0, y1 = image.get_extent()
            found.append((area(ax.transData.transform([[x0, y0], [x1, y1]])), None))
    box = ax.get_window_extent()
    clipped = []
    for disp, xy in found:
        inside = ((disp[:, 0] >= box.x0 - 0.5) & (disp[:, 0] <= box.x1 + 0.5) &
                  (disp[:, 1] >= box.y0 - 0.5) & (disp[:, 1] <= box.y1 + 0.5))
        clipped.append((disp[inside], xy))
    return clipped


def area(corners, step=3.0):
    """A filled rectangle (two display corners) as a grid of points every `step` pixels."""
    (x0, y0), (x1, y1) = np.sort(corners, axis=0)
    xs = np.arange(x0, x1 + step, step)
    ys = np.arange(y0, y1 + step, step)
    gx, gy = np.meshgrid(np.clip(xs, x0, x1), np.clip(ys, y0, y1))
    return np.column_stack([gx.ravel(), gy.ravel()])


def check_legends(name, fig):
    bad = []
    renderer = fig.canvas.get_renderer()
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    everything = [(ax, data_points(ax)) for ax in fig.axes if ax.get_visible()]
    for leg in legends:
        if not leg.get_visible():
            continue
        box = leg.get_window_extent(renderer)
        for ax, sets in everything:
            n = 0
            for disp, _ in sets:
                n += int(np.count_nonzero((disp[:, 0] > box.x0) & (disp[:, 0] < box.x1) &
                                          (disp[:, 1] > box.y0) & (disp[:, 1] < box.y1)))
            if n:
                title = leg.get_texts()[0].get_text() if leg.get_texts() else ""
                bad.append(f"{name}: the legend ({title!r} ...) covers {n} plotted points of axes "
                           f"{ax.get_title()!r}")
    return bad


def inside(value, limits, slack=1e-9):
    lo, hi = sorted(limits)
    return lo - slack * max(1.0, abs(hi - lo)) <= value <= hi + slack * max(1.0, abs(hi - lo))


def check_quoted(name, fig):
    bad = []
    for ax, which, value, what in getattr(fig, "oilc_quoted", []):
        limits = ax.get_xlim() if which == "x" else ax.get_ylim()
        if not inside(value, limits):
            bad.append(f"{name}: the quoted {what} = {value:g} lies off the {which} axis {limits}")
    for ax in fig.axes:
        for t in ax.texts:
            if isinstance(t, mtext.Annotation) and t.xycoords == "data":
                x, y = t.xy
                if not (inside(x, ax.get_xlim()) and inside(y, ax.get_ylim())):
                    bad.append(f"{name}: the annotation {t.get_text()!r} points at ({x:g}, {y:g}), off the axes")
    return bad


def check_clipping(name, fig):
    bad = []
    for ax in fig.axes:
        if getattr(ax, "oilc_clipped", None) or not ax.get_visible():
            continue
        xlim, ylim = sorted(ax.get_xlim()), sorted(ax.get_ylim())
        # lines and scatter points in data coordinates (reference lines such as axhline span the
        # axes in axes coordinates and are left out)
        plotted = [(a, a.get_xydata()) for a in ax.lines if a.get_transform() == ax.transData]
        plotted += [(a, a.get_offsets()) for a in ax.collections
                    if isinstance(a, mcoll.PathCollection) and a.get_offset_transform() == ax.transData]
        for line, xy in plotted:
            if not line.get_visible():
                continue
            xy = np.asarray(xy, float).reshape(-1, 2)
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            tol_x, tol_y = 1e-9 * (xlim[1] - xlim[0]), 1e-9 * (ylim[1] - ylim[0])
            out = ((xy[:, 0] < xlim[0] - tol_x) | (xy[:, 0] > xlim[1] + tol_x) |
                   (xy[:, 1] < ylim[0] - tol_y) | (xy[:, 1] > ylim[1] + tol_y))
            if out.any():
                bad.append(f"{name}: {np.count_nonzero(out)} points of {line.get_label()!r} lie outside the limits "
                           f"of axes {ax.get_title()!r} (x {tuple(xlim)}, y {tuple(ylim)})")
    return bad


CHECKS = [check_units, check_legends, check_quoted, check_clipping]


def check(entry):
    entry.fig.canvas.draw()
    return [msg for c in CHECKS for msg in c(entry.name, entry.fig)]


def self_test(report, folder):
    """Plants one defect per check in a drawn figure and requires the check to report it."""
    entries = {e.name: e for e in report.build_figures(folder, only=["robust_sensitivity.png", "sim_fig4_2.png"])}
    failures = []
    for e in entries.values():
        if check(e):
            failures.append(f"self-test: {e.name} fails before any defect is planted: {check(e)}")
    rs = entries["robust_sensitivity.png"].fig
    mass_ax = rs.axes[0]
    planted = [
        ("a label without its unit", check_units, lambda: mass_ax.set_xlabel("mass error"),
         lambda old: mass_ax.set_xlabel(old), mass_ax.get_xlabel()),
        ("the mass axis cut to +-0.3 (the quoted tolerance off-axis)", check_quoted,
         lambda: mass_ax.set_xlim(-0.3, 0.3), lambda old: mass_ax.set_xlim(old), mass_ax.get_xlim()),
        ("a y range that clips the curves", check_clipping, lambda: mass_ax.set_ylim(0, 0.5),
         lambda old: mass_ax.set_ylim(old), mass_ax.get_ylim()),
    ]
    for what, fn, plant, undo, old in planted:
        plant()
        rs.canvas.draw()
        if not fn("robust_sensitivity.png", rs):
            failures.append(f"self-test: {fn.__name__} missed {what}")
        undo(old)
    sim = entries["sim_fig4_2.png"].fig
    ax = sim.axes[0]
    legend = ax.legend(loc="center")  # over the curves, where the issue found it
    sim.canvas.draw()
    if not check_legends("sim_fig4_2.png", sim):
        failures.append("self-test: check_legends missed a legend moved onto the curves")
    legend.remove()
    return failures


def main(argv):
    if argv and argv[0] == "--self-test":
        report, folder = load(argv[1]), argv[2]
        failures = self_test(report, folder)
        for f in failures:
            print(f)
        if failures:
            return 1
        print("report_figures self-test: every check fails on its planted defect")
        return 0
    report, folder, only = load(argv[0]), argv[1], argv[2:] or None
    entries = report.build_figures(folder, only=only)
    failures = []
    for e in entries:
        failures += check(e)
    for f in failures:
        print(f)
    print(f"report_figures: {len(entries)} figures, {len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
