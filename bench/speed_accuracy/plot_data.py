"""What a plot shows, as data: a figure of panels, each panel one metric on
each axis, each panel's series of points. The report builds one of these
per plot and stores it beside the PNG (NAME.json, format dropref-plot/1);
the PNG is drawn from that file (plots.draw), so the picture and the data
it claims to show cannot part.

The file:

    {"format": "dropref-plot/1", "title": ...,
     "panels": [{"title": ..., "x_metric": ..., "y_metric": ...,
                 "x_ticks": "auto" | "data", "zero_note": ... | null,
                 "hlines": [{"y": ..., "label": ...}],
                 "series": [{"name": ..., "metric": ..., "connect": bool,
                             "front": bool,
                             "points": [{"label": ..., "x": ..., "y": ...,
                                         "x_min": ..., "x_max": ...,
                                         "row": ... | null, "annotate": bool,
                                         "on_front": bool}]}]}]}

`metric` is the quantity a series' y values are (every series of a panel
must be the panel's y_metric: one metric per axis); `front` asks for the
series' Pareto front (time and error both smaller is better); `on_front`
is filled in when the figure is saved.
"""
import json
import math
import os

FORMAT = "dropref-plot/1"


def pareto_front(points):
    """Indices of the (x, y) points no other point beats on both (less or
    equal on both, less on one), smallest x first; non-finite points are
    never on it."""
    front = []
    for i, (x, y) in enumerate(points):
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        if not any(j != i and math.isfinite(x2) and math.isfinite(y2) and x2 <= x and
                   y2 <= y and (x2 < x or y2 < y) for j, (x2, y2) in enumerate(points)):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


class Series:
    def __init__(self, name, metric, connect, front):
        self.name = name
        self.metric = metric
        self.connect = connect
        self.front = front
        self.points = []

    def point(self, label, x, y, x_range=None, row=None, annotate=True):
        """One point; x_range is (min, max) of the repeated runs."""
        lo, hi = x_range if x_range else (x, x)
        self.points.append({"label": str(label), "x": float(x), "y": float(y),
                            "x_min": float(lo), "x_max": float(hi), "row": row,
                            "annotate": bool(annotate)})
        return self

    def as_dict(self):
        pts = [dict(p) for p in self.points]
        on = set(pareto_front([(p["x"], p["y"]) for p in pts])) if self.front else set()
        for i, p in enumerate(pts):
            p["on_front"] = i in on
        return {"name": self.name, "metric": self.metric, "connect": self.connect,
                "front": self.front, "points": pts}


class Panel:
    def __init__(self, x_metric, y_metric, title="", zero_note=None, x_ticks="auto"):
        self.x_metric = x_metric
        self.y_metric = y_metric
        self.title = title
        self.zero_note = zero_note
        self.x_ticks = x_ticks
        self.hlines = []
        self.series_list = []

    def series(self, name, metric=None, connect=True, front=True):
        """A series of this panel; its metric is the panel's unless named
        (and then it must still be the panel's: the check rejects two)."""
        s = Series(name, metric or self.y_metric, connect, front)
        self.series_list.append(s)
        return s

    def hline(self, y, label):
        self.hlines.append({"y": float(y), "label": label})

    def as_dict(self):
        return {"title": self.title, "x_metric": self.x_metric, "y_metric": self.y_metric,
                "x_ticks": self.x_ticks, "zero_note": self.zero_note, "hlines": self.hlines,
                "series": [s.as_dict() for s in self.series_list]}


class Figure:
    def __init__(self, title):
        self.title = title
        self.panels = []

    def panel(self, x_metric, y_metric, **kw):
        p = Panel(x_metric, y_metric, **kw)
        self.panels.append(p)
        return p

    def as_dict(self):
        return {"format": FORMAT, "title": self.title,
                "panels": [p.as_dict() for p in self.panels]}


def _finite_or_none(v):
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


def write(path, figure):
    """Stores the figure's data (NaN and infinities as null: JSON has
    neither) to a temporary name and renames it; returns the dict."""
    d = figure.as_dict()
    for panel in d["panels"]:
        for s in panel["series"]:
            for p in s["points"]:
                for k in ("x", "y", "x_min", "x_max"):
                    p[k] = _finite_or_none(p[k])
    with open(path + ".tmp", "w") as f:
        json.dump(d, f, indent=1, ensure_ascii=False)
        f.write("\n")
    os.replace(path + ".tmp", path)
    return d


def read(path):
    """A dropref-plot/1 file, null read back as NaN."""
    with open(path) as f:
        d = json.load(f)
    if d.get("format") != FORMAT:
        raise ValueError(f"{path}: format: expected {FORMAT}, got {d.get('format')!r}")
    nan = float("nan")
    for panel in d["panels"]:
        for s in panel["series"]:
            for p in s["points"]:
                for k in ("x", "y", "x_min", "x_max"):
                    if p[k] is None:
                        p[k] = nan
    return d
