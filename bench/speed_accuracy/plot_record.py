"""What matplotlib drew, written beside the PNG (NAME.axes.json, format
dropref-plot-axes/1): per panel the axes' scale, limits, label and tick
labels, the positions of the markers and of the Pareto rings per series,
the draw order of error bars, markers and rings; and every text of the
figure with its box in display pixels (origin bottom left). A check can
then hold the picture to its data file without reading pixels.

The artists are found by their gid, which plots.draw sets (and a test's
own figure can set): an axes "panel:I", lines "points:K", "front:K",
"connect:K", "frontline:K", error bars "errorbar:K" (K: the series' index
in its panel), "floor" (where zeros are drawn on a log axis), "hline:J";
texts "label" (a point's label), "key" (the table of numbered labels).
A label's box is its text alone; its leader line, where it has one, is
recorded apart as the segment from its point to the label's anchor.
"""
import json
import math
import os

from matplotlib.text import Annotation, Text

FORMAT = "dropref-plot-axes/1"


def _box(artist, renderer, instance=None):
    """The artist's box in display pixels; _box(Text, renderer, annotation)
    takes an annotation's text alone (its own extent adds the arrow)."""
    b = artist.get_window_extent(instance, renderer) if instance is not None else \
        artist.get_window_extent(renderer)
    return [round(b.x0, 2), round(b.y0, 2), round(b.x1, 2), round(b.y1, 2)]


def _visible_text(t):
    return t is not None and t.get_visible() and t.get_text().strip() != ""


def _ticks(axis, lo, hi):
    """The tick labels drawn on one axis: visible, non-empty, inside the
    view interval."""
    out = []
    lo, hi = min(lo, hi), max(lo, hi)
    span = (hi - lo) or 1.0
    ticks = list(axis.get_major_ticks()) + list(axis.get_minor_ticks())
    locs = list(axis.get_majorticklocs()) + list(axis.get_minorticklocs())
    for tick, loc in zip(ticks, locs):
        if not (lo - 1e-9 * span <= loc <= hi + 1e-9 * span):
            continue
        if _visible_text(tick.label1):
            out.append((loc, tick.label1))
    return out


def _line_points(line):
    return [[float(x), float(y)] for x, y in line.get_xydata()
            if math.isfinite(x) and math.isfinite(y)]


def describe(fig):
    """The dropref-plot-axes/1 dict of a drawn figure."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = []

    def text(role, artist, panel=None):
        if _visible_text(artist):
            texts.append({"role": role, "text": artist.get_text(), "panel": panel,
                          "box": _box(artist, renderer)})
    for t in fig.texts:
        text("key" if t.get_gid() == "key" else "title", t)
    for leg in fig.legends:
        texts.append({"role": "legend", "text": " | ".join(x.get_text() for x in leg.texts),
                      "panel": None, "box": _box(leg, renderer)})
    panels = []
    for ax in fig.axes:
        gid = ax.get_gid() or ""
        if not gid.startswith("panel:"):
            continue
        i = int(gid.split(":")[1])
        axes = {}
        for name, axis, lim in (("x", ax.xaxis, ax.get_xlim()), ("y", ax.yaxis, ax.get_ylim())):
            ticks = _ticks(axis, *lim)
            for _, label in ticks:
                text(f"{name}tick", label, i)
            text(f"{name}label", axis.label, i)
            text(f"{name}offset", axis.get_offset_text(), i)
            axes[name] = {"scale": axis.get_scale(), "limits": [float(lim[0]), float(lim[1])],
                          "label": axis.label.get_text(),
                          "ticks": [{"value": float(v), "text": lab.get_text()}
                                    for v, lab in ticks]}
        for t in (ax.title, ax._left_title, ax._right_title):
            text("title", t, i)
        for t in ax.texts:
            role = "label" if t.get_gid() in (None, "label") else t.get_gid()
            if not _visible_text(t):
                continue
            # a label's own box, without its leader line (recorded apart)
            entry = {"role": role, "text": t.get_text(), "panel": i,
                     "box": _box(Text, renderer, t)}
            if isinstance(t, Annotation) and t.arrow_patch is not None:
                p = ax.transData.transform(t.xy)
                k = fig.dpi / 72.0
                entry["leader"] = [[round(float(p[0]), 2), round(float(p[1]), 2)],
                                   [round(float(p[0] + t.xyann[0] * k), 2),
                                    round(float(p[1] + t.xyann[1] * k), 2)]]
            texts.append(entry)
        if ax.get_legend() is not None:
            leg = ax.get_legend()
            texts.append({"role": "legend", "text": " | ".join(x.get_text() for x in leg.texts),
                          "panel": i, "box": _box(leg, renderer)})
        series = {}
        floor = None
        for line in ax.lines:
            g = line.get_gid() or ""
            kind, _, k = g.partition(":")
            if g == "floor":
                floor = float(line.get_ydata()[0])
            elif kind in ("points", "front", "connect", "frontline") and k.isdigit():
                s = series.setdefault(int(k), {})
                s[kind] = _line_points(line)
                s[kind + "_zorder"] = line.get_zorder()
        for coll in ax.collections:
            g = coll.get_gid() or ""
            kind, _, k = g.partition(":")
            if kind == "errorbar" and k.isdigit():
                s = series.setdefault(int(k), {})
                s["errorbar_zorder"] = coll.get_zorder()
                s["errorbar_alpha"] = coll.get_alpha() if coll.get_alpha() is not None else 1.0
        panels.append({"panel": i, "box": _box(ax, renderer), "x": axes["x"], "y": axes["y"],
                       "floor": floor,
                       "series": [dict(index=k, **v) for k, v in sorted(series.items())]})
    w, h = fig.canvas.get_width_height()
    return {"format": FORMAT, "figure": {"width_px": w, "height_px": h},
            "panels": sorted(panels, key=lambda p: p["panel"]), "texts": texts}


def write(path, fig):
    d = describe(fig)
    with open(path + ".tmp", "w") as f:
        json.dump(d, f, indent=1, ensure_ascii=False)
        f.write("\n")
    os.replace(path + ".tmp", path)
    return d
