"""The report's plots, drawn with matplotlib (Debian's python3-matplotlib,
no display: the Agg backend) from their data files (plot_data): for
plots/NAME.png the data is plots/NAME.json and what matplotlib drew,
axes and text boxes, plots/NAME.axes.json (plot_record), which
tests/report/check_plots.py holds to the data.

How a plot reads: one metric per axis (a figure of several metrics has a
panel each); each axis linear unless its values span more than 2× (then
log, zeros drawn on a dotted floor line); each series' Pareto front
ringed and joined by a dashed staircase; the min–max range of the
repeated runs drawn thin and light under the points; point labels placed
where they touch nothing (plot_layout.place), numbered with a key beside
the legend when they do not all fit; the legend outside the panels.
"""
import math
import os
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter  # noqa: E402

from . import plot_data, plot_layout, plot_record  # noqa: E402
from .plot_data import Figure  # noqa: E402,F401  (the callers' way in)

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
          "#bcbd22"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]
FONT = 7
PANEL_W, PANEL_H, SIDE_W = 5.4, 4.2, 2.5  # inches: a panel, the legend column


def power(n):
    """A power of ten as a plot or a title writes it: 10³."""
    if n <= 0:
        return str(n)
    return "10" + str(int(round(math.log10(n)))).translate(plot_layout.SUPERSCRIPT)


def paths(png):
    """The data file and the axes record of a plot."""
    stem = os.path.splitext(png)[0]
    return stem + ".json", stem + ".axes.json"


class Fronts:
    """The table rows on each series' Pareto front, as drawn."""

    def __init__(self, data):
        self.by_panel = [{s["name"]: {p["row"] for p in s["points"]
                                      if p["on_front"] and p["row"] is not None}
                          for s in panel["series"]} for panel in data["panels"]]

    def rows(self, series=None, panel=None):
        """The rows on the fronts of the named series (every series when
        None) of one panel (every panel when None)."""
        out = set()
        for i, fronts in enumerate(self.by_panel):
            if panel in (None, i):
                for name, rows in fronts.items():
                    if series in (None, name):
                        out |= rows
        return out


def draw(png, figure):
    """Writes the figure's data file, draws the PNG from it (through a
    temporary name) and records its axes. Returns the Fronts."""
    data_path, axes_path = paths(png)
    plot_data.write(data_path, figure)
    data = plot_data.read(data_path)
    fig = render(data)
    fig.savefig(png + ".tmp", format="png")
    plot_record.write(axes_path, fig)
    plt.close(fig)
    os.replace(png + ".tmp", png)
    return Fronts(data)


def _drawn(p, floor):
    """Where a point goes: zeros on the floor line of a log axis."""
    return p["x"], (floor if floor is not None and p["y"] == 0 else p["y"])


def _ok(p):
    return math.isfinite(p["x"]) and math.isfinite(p["y"])


def _axis_values(panel):
    xs, ys = [], []
    for s in panel["series"]:
        for p in s["points"]:
            if _ok(p):
                xs += [p["x"]] + [v for v in (p["x_min"], p["x_max"]) if math.isfinite(v)]
                ys.append(p["y"])
    ys += [h["y"] for h in panel["hlines"]]
    return xs, ys


def _set_ticks(axis, lo, hi, scale, data_ticks=None, integer=False, floor=None):
    """The ticks and their labels; on a log axis with zeros, the floor
    line's tick reads "0" and no other tick sits within 2× above it."""
    ticks = sorted(t for t in set(data_ticks or ()) if lo <= t <= hi)
    if len(ticks) >= 2:
        pass  # the data's own values (thread counts, Δp, N)
    elif scale == "log":
        ticks = plot_layout.log_ticks(lo, hi)
    else:
        ticks = plot_layout.linear_ticks(lo, hi, integer)
    if floor is not None:
        ticks = [t for t in ticks if t >= 2 * floor]
    texts = {t: plot_layout.number_text(t, powers=scale == "log" and
                                        plot_layout.decades_only(ticks))
             for t in ticks}
    if floor is not None:
        ticks = [floor] + ticks
        texts[floor] = "0"
    axis.set_major_locator(FixedLocator(ticks))
    axis.set_major_formatter(FuncFormatter(lambda v, pos: texts.get(v, "")))
    axis.set_minor_formatter(NullFormatter())
    return texts


def _thin_ticks(fig, axes_texts):
    """Drops every other tick label (the ticks stay) of each axis whose
    labels touch, until none do. axes_texts: [(axis, its tick texts)]."""
    renderer = fig.canvas.get_renderer()
    for _ in range(4):
        fig.canvas.draw()  # one layout for every axis of the figure
        crowded = 0
        for axis, texts in axes_texts:
            labels = sorted(((t.get_loc(), t.label1) for t in axis.get_major_ticks()
                             if t.label1.get_text()), key=lambda x: x[0])
            boxes = [plot_layout.box_of(lab, renderer) for _, lab in labels]
            if not any(plot_layout.overlap(a, b, 2.0) for a, b in zip(boxes, boxes[1:])):
                continue
            crowded += 1
            keep = {loc for k, (loc, _) in enumerate(labels) if k % 2 == 0}
            for v in list(texts):
                if v not in keep:
                    texts[v] = ""
        if not crowded:
            return


def _panel_axes(ax, panel):
    """Scales, limits and ticks of one panel; returns the zero floor (or
    None) and the tick texts per axis."""
    xs, ys = _axis_values(panel)
    xscale = plot_layout.choose_scale(xs)
    yscale = plot_layout.choose_scale(ys, zero_floor=True)
    floor = None
    if yscale == "log" and any(v == 0 for v in ys):
        floor = plot_layout.zero_floor(ys)
        ys = [v if v > 0 else floor for v in ys]
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    xlim = plot_layout.limits(xs, xscale)
    ylim = plot_layout.limits(ys, yscale)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    data_x = [p["x"] for s in panel["series"] for p in s["points"] if _ok(p)] \
        if panel["x_ticks"] == "data" else None
    integer_x = all(float(v).is_integer() for v in xs)
    tx = _set_ticks(ax.xaxis, *xlim, xscale, data_x, integer_x)
    ty = _set_ticks(ax.yaxis, *ylim, yscale, floor=floor)
    return floor, tx, ty


def _styles(data):
    """One colour and marker per series name across the figure's panels."""
    names = []
    for panel in data["panels"]:
        for s in panel["series"]:
            if s["name"] not in names:
                names.append(s["name"])
    return {n: (COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)]) for i, n in enumerate(names)}


def _draw_series(ax, k, s, floor, color, marker):
    pts = [p for p in s["points"] if _ok(p)]
    if not pts:
        return
    xs = [_drawn(p, floor)[0] for p in pts]
    ys = [_drawn(p, floor)[1] for p in pts]
    lo = [max(0.0, p["x"] - p["x_min"]) if math.isfinite(p["x_min"]) else 0.0 for p in pts]
    hi = [max(0.0, p["x_max"] - p["x"]) if math.isfinite(p["x_max"]) else 0.0 for p in pts]
    if any(lo) or any(hi):
        # the runs' range: thin, light and under everything else
        bars = ax.errorbar(xs, ys, xerr=[lo, hi], fmt="none", ecolor=color, elinewidth=0.6,
                           alpha=0.3, capsize=0, zorder=1.5)
        for coll in bars.lines[2]:
            coll.set_gid(f"errorbar:{k}")
    if s["connect"] and len(pts) > 1:
        # faint where the front's staircase is the line to read, plain in a
        # line plot
        ax.plot(xs, ys, "-", color=color, lw=0.7 if s["front"] else 1.2,
                alpha=0.45 if s["front"] else 0.9, zorder=2, gid=f"connect:{k}")
    ax.plot(xs, ys, ls="none", marker=marker, ms=5, color=color, zorder=3, gid=f"points:{k}")
    front = sorted((_drawn(p, floor) for p in pts if p["on_front"]), key=lambda q: q[0])
    if front:
        ax.step([q[0] for q in front], [q[1] for q in front], where="post", color=color,
                lw=1.0, ls="--", alpha=0.5, zorder=2.5, gid=f"frontline:{k}")
        ax.plot([q[0] for q in front], [q[1] for q in front], ls="none", marker="o",
                mfc="none", mec=color, ms=11, mew=1.3, zorder=4, gid=f"front:{k}")


def _marker_boxes(ax, panel, floor, px_per_pt):
    """Every marker and ring of a panel as a box (no label may cover one)
    and its centre, in display pixels."""
    boxes, centres = [], []
    for s in panel["series"]:
        for p in s["points"]:
            if not _ok(p):
                continue
            px, py = ax.transData.transform(_drawn(p, floor))
            r = (11 if p["on_front"] else 6) / 2 * px_per_pt
            boxes.append((px - r, py - r, px + r, py + r))
            centres.append((px, py))
    return boxes, centres


def _line_segments(ax, panel, floor):
    """The segments of the series' lines and the fronts' staircases, in
    display pixels: labels keep off them where they can."""
    segs = []
    for s in panel["series"]:
        pts = [_drawn(p, floor) for p in s["points"] if _ok(p)]
        chains = [pts] if s["connect"] else []
        front = sorted((_drawn(p, floor) for p in s["points"] if _ok(p) and p["on_front"]),
                       key=lambda q: q[0])
        stairs = []
        for a, b in zip(front, front[1:]):
            stairs += [a, (b[0], a[1])]
        chains.append(stairs + front[-1:])
        for chain in chains:
            disp = [tuple(ax.transData.transform(q)) for q in chain]
            segs += list(zip(disp, disp[1:]))
    return segs


def _label_items(fig, ax, panel, floor, texts):
    """(w, h, px, py) of each label text of a panel, its point in pixels."""
    renderer = fig.canvas.get_renderer()
    items = []
    for s, text in texts:
        probe = ax.text(0, 0, text, fontsize=FONT)
        b = probe.get_window_extent(renderer)
        probe.remove()
        px, py = ax.transData.transform(_drawn(s, floor))
        items.append((b.width, b.height, px, py))
    return items


def _coincident(ax, points, floor, within_px=4.0):
    """The points in groups whose markers sit on one another (centres
    within a few pixels), in the points' order."""
    groups = []
    for p in points:
        d = ax.transData.transform(_drawn(p, floor))
        for centre, members in groups:
            if math.hypot(centre[0] - d[0], centre[1] - d[1]) <= within_px:
                members.append(p)
                break
        else:
            groups.append((d, [p]))
    return [members for _, members in groups]


def _key(fig, legend, entries):
    """The key of numbered labels under the legend, wrapped to the legend
    column and cut (saying how many are left out: the data file has them
    all) where the figure ends."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    lb = legend.get_window_extent(renderer)
    lines = []
    for number, label in entries:
        wrapped = textwrap.wrap(label, 36) or [""]
        lines.append([(f"{number}  " if number else "") + wrapped[0]] +
                     ["     " + w for w in wrapped[1:]])
    line_px = FONT * 1.25 * fig.dpi / 72.0
    room = int((lb.y0 - 8 - 6) / line_px)
    out, used = [], 0
    for k, entry in enumerate(lines):
        rest = len(lines) - k - 1
        if used + len(entry) + (1 if rest else 0) > room:
            out.append(f"… {len(lines) - k} more in the plot's data file")
            break
        out += entry
        used += len(entry)
    x, y = fig.transFigure.inverted().transform((lb.x0, lb.y0 - 8))
    fig.text(x, y, "\n".join(out), fontsize=FONT, va="top", ha="left", gid="key",
             linespacing=1.1)


def _labels(fig, ax, panel, floor, numbering):
    """Places the labels of a panel's points; where they do not all fit,
    numbers instead (the key beside the legend names them). Returns the
    key's entries (number, label)."""
    px_per_pt = fig.dpi / 72.0
    todo = [p for s in panel["series"] for p in s["points"] if _ok(p) and p["annotate"]]
    if not todo:
        return []
    fig.canvas.draw()
    b = ax.get_window_extent(fig.canvas.get_renderer())
    area = (b.x0 + 2, b.y0 + 2, b.x1 - 2, b.y1 - 2)
    obstacles, centres = _marker_boxes(ax, panel, floor, px_per_pt)
    lines = _line_segments(ax, panel, floor)
    texts = [(p, p["label"]) for p in todo]
    spots = plot_layout.place(_label_items(fig, ax, panel, floor, texts), area, obstacles,
                              px_per_pt, lines, centres)
    key = []
    if not all(spots):
        # numbers, one per spot: points drawn on one another share a tag "3–5"
        texts, n = [], numbering[0]
        for group in _coincident(ax, todo, floor):
            tag = str(n + 1) if len(group) == 1 else f"{n + 1}–{n + len(group)}"
            texts.append((group[0], tag))
            key += [(str(n + 1 + i), p["label"]) for i, p in enumerate(group)]
            n += len(group)
        numbering[0] = n
        spots = plot_layout.place(_label_items(fig, ax, panel, floor, texts), area, obstacles,
                                  px_per_pt, lines, centres)
        unmarked = {t for (_, t), spot in zip(texts, spots) if spot is None}
        if unmarked:
            key.append(("", "unmarked for want of room: " + ", ".join(sorted(unmarked))))
    for (p, text), spot in zip(texts, spots):
        if spot is None:
            continue
        _, ha, va, off, leader = spot
        ax.annotate(text, _drawn(p, floor), xytext=off, textcoords="offset points",
                    ha=ha, va=va, fontsize=FONT, zorder=5, gid="label", annotation_clip=False,
                    arrowprops=dict(arrowstyle="-", lw=0.5, color="#777", shrinkA=0,
                                    shrinkB=2) if leader else None)
    return key


def _legend_entries(data, floors, styles):
    handles, names, seen = [], [], set()
    any_front = False
    for i, panel in enumerate(data["panels"]):
        for s in panel["series"]:
            if s["name"] in seen:
                continue
            seen.add(s["name"])
            color, marker = styles[s["name"]]
            handles.append(Line2D([], [], color=color, marker=marker, ms=5,
                                  lw=0 if not s["connect"] else 0.7 if s["front"] else 1.2))
            names.append(s["name"])
            any_front |= any(p["on_front"] for p in s["points"])
        for h in panel["hlines"]:
            if h["label"] not in seen:
                seen.add(h["label"])
                handles.append(Line2D([], [], color="#888", lw=0.8, ls="--"))
                names.append(h["label"])
        note = panel.get("zero_note") or ("0" if floors[i] else None)
        if floors[i]:
            note += " (drawn on the dotted line)"
        if note and note not in seen:
            seen.add(note)
            handles.append(Line2D([], [], color="#888", lw=0.6, ls=":" if floors[i] else "none"))
            names.append(note)
    if any_front:
        handles.append(Line2D([], [], ls="none", marker="o", mfc="none", mec="#444", ms=9,
                              mew=1.2))
        names.append("Pareto front of the series (ringed)")
    return handles, ["\n".join(textwrap.wrap(n, 34)) for n in names]


def render(data):
    """A matplotlib figure of a dropref-plot/1 dict."""
    n = len(data["panels"])
    width = PANEL_W * n + SIDE_W
    fig, axes = plt.subplots(1, n, figsize=(width, PANEL_H), dpi=100, squeeze=False)
    axes = axes[0]
    fig.suptitle(data["title"], fontsize=10)
    styles = _styles(data)
    floors, ticks = [], []
    for i, (ax, panel) in enumerate(zip(axes, data["panels"])):
        ax.set_gid(f"panel:{i}")
        floor, tx, ty = _panel_axes(ax, panel)
        floors.append(floor)
        ticks.append((tx, ty))
        ax.set_xlabel(panel["x_metric"], fontsize=8)
        ax.set_ylabel(panel["y_metric"], fontsize=8)
        ax.tick_params(labelsize=FONT)
        if panel["title"]:
            ax.set_title(panel["title"], fontsize=9)
        ax.grid(True, which="major", lw=0.3, alpha=0.5)
        if floor is not None:
            ax.axhline(floor, color="#888", lw=0.6, ls=":", gid="floor", zorder=1)
        for j, h in enumerate(panel["hlines"]):
            ax.axhline(h["y"], color="#888", lw=0.8, ls="--", gid=f"hline:{j}", zorder=1)
        for k, s in enumerate(panel["series"]):
            _draw_series(ax, k, s, floor, *styles[s["name"]])
    handles, names = _legend_entries(data, floors, styles)
    side = SIDE_W / width
    fig.tight_layout(rect=(0, 0, 1 - side, 1))
    legend = fig.legend(handles, names, loc="upper left", fontsize=FONT,
                        bbox_to_anchor=(1 - side + 0.01, 0.92), frameon=True)
    _thin_ticks(fig, [(axis, texts) for ax, (tx, ty) in zip(axes, ticks)
                      for axis, texts in ((ax.xaxis, tx), (ax.yaxis, ty))])
    numbering, key = [0], []
    for ax, panel, floor in zip(axes, data["panels"], floors):
        key += _labels(fig, ax, panel, floor, numbering)
    if key:
        _key(fig, legend, key)
    return fig
