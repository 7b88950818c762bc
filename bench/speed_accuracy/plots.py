"""The report's plots, drawn with matplotlib (Debian's python3-matplotlib,
no display: the Agg backend): error against time on log–log axes with the
Pareto front marked, and a few plain line plots.
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _save(fig, path):
    """Writes the figure to a temporary name and renames it."""
    fig.savefig(path + ".tmp", format="png")
    plt.close(fig)
    os.replace(path + ".tmp", path)


def _finish(fig, ax, path, title, xlabel, ylabel):
    """The labels, grid and legend every plot of the report has; then saves it."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    _save(fig, path)


def pareto_front(points):
    """Indices of the points no other point beats on both time and error
    (less or equal on both, less on one), fastest first."""
    front = []
    for i, (t, e) in enumerate(points):
        if not (math.isfinite(t) and math.isfinite(e)):
            continue
        dominated = False
        for j, (t2, e2) in enumerate(points):
            if j == i or not (math.isfinite(t2) and math.isfinite(e2)):
                continue
            if t2 <= t and e2 <= e and (t2 < t or e2 < e):
                dominated = True
                break
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def error_vs_time(path, title, points, xlabel="time (s, median)", ylabel="error",
                  zero_note="0: the reference itself", front_series=None, front_among=None):
    """points: [(label, time, error, series, (tmin, tmax))]; an error of 0
    (the reference, or an identical image) is drawn on a floor line below
    the smallest positive error. The Pareto front is taken over every point,
    or over the points of `front_series` only (when the series measure
    different things), or over the indices `front_among` (when the points
    come from different scenes). Returns the front's indices into points."""
    pairs = [(p[1], p[2]) for p in points]
    candidates = [i for i, p in enumerate(points) if front_series in (None, p[3]) and
                  (front_among is None or i in front_among)]
    front = {candidates[i] for i in pareto_front([pairs[i] for i in candidates])}
    positive = [e for _, e in pairs if e > 0 and math.isfinite(e)]
    floor = (min(positive) / 10.0) if positive else 1e-6
    fig, ax = plt.subplots(figsize=(7.2, 4.6), dpi=100)
    series = []
    for p in points:
        if p[3] not in series:
            series.append(p[3])
    markers = ["o", "s", "^", "D", "v", "P", "X", "*"]
    for k, name in enumerate(series):
        xs, ys, xerr_lo, xerr_hi = [], [], [], []
        for p in points:
            if p[3] != name or not math.isfinite(p[1]) or not math.isfinite(p[2]):
                continue
            xs.append(p[1])
            ys.append(p[2] if p[2] > 0 else floor)
            lo, hi = p[4] if len(p) > 4 and p[4] else (p[1], p[1])
            xerr_lo.append(max(0.0, p[1] - lo))
            xerr_hi.append(max(0.0, hi - p[1]))
        if not xs:
            continue
        ax.errorbar(xs, ys, xerr=[xerr_lo, xerr_hi], fmt=markers[k % len(markers)] + "-",
                    ms=5, lw=0.8, capsize=2, label=name or None, alpha=0.85)
    for i, p in enumerate(points):
        if not (math.isfinite(p[1]) and math.isfinite(p[2])):
            continue
        y = p[2] if p[2] > 0 else floor
        ax.annotate(p[0], (p[1], y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    fx = [points[i][1] for i in sorted(front, key=lambda i: points[i][1])]
    fy = [max(points[i][2], floor) for i in sorted(front, key=lambda i: points[i][1])]
    if fx:
        ax.step(fx, fy, where="post", color="#c2410c", lw=1.2, alpha=0.7)
        ax.plot(fx, fy, "o", mfc="none", mec="#c2410c", ms=11, mew=1.5, label="Pareto front")
    if any(e == 0 for _, e in pairs):
        ax.axhline(floor, color="#888", lw=0.6, ls=":")
        ax.text(0.01, floor, " " + zero_note, transform=ax.get_yaxis_transform(), fontsize=7,
                va="bottom", color="#555")
    ax.set_xscale("log")
    ax.set_yscale("log")
    _finish(fig, ax, path, title, xlabel, ylabel)
    return sorted(front)


def lines(path, title, xs, series, xlabel, ylabel, logx=True, logy=True, hlines=()):
    """series: [(name, [y per x])]; hlines: [(y, label)]."""
    fig, ax = plt.subplots(figsize=(7.2, 4.4), dpi=100)
    markers = ["o", "s", "^", "D", "v", "P", "X", "*"]
    for k, (name, ys) in enumerate(series):
        pts = [(x, y) for x, y in zip(xs, ys) if y is not None and math.isfinite(y) and y > 0]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], markers[k % len(markers)] + "-",
                    ms=5, lw=1, label=name)
    for y, label in hlines:
        ax.axhline(y, color="#888", lw=0.8, ls="--")
        ax.text(0.01, y, " " + label, transform=ax.get_yaxis_transform(), fontsize=7,
                va="bottom", color="#555")
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    _finish(fig, ax, path, title, xlabel, ylabel)
