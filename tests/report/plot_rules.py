"""The rules a plot of the speed–accuracy report must keep, checked from
its data file (NAME.json, dropref-plot/1) and the record of what
matplotlib drew (NAME.axes.json, dropref-plot-axes/1) — written on its own
here, sharing no code with bench/speed_accuracy, so a mistake there is not
repeated here.

  scale     an axis whose values span 2× or less is linear; a log axis
            holds only positive values (zeros only on y, drawn on a floor
            line below every positive value)
  limits    every value (points, the runs' min–max, reference lines, the
            floor) lies inside the axis limits
  drawn     each series' markers are its finite points, in order
  pareto    the ringed points of a series are exactly its non-dominated
            points (no other point as fast and as accurate, better on one)
            and the data file marks those and no other; a series without a
            front has no rings
  metric    every series of a panel is the panel's metric, the axis labels
            are the panel's metrics, and a label names one metric
  overlap   no two texts (titles, axis and tick labels, point labels, the
            legend, the key) overlap in display pixels; each lies inside
            the figure; no label's leader line runs through another text
  ticks     each axis has at least two tick labels
  layering  the runs' ranges (error bars) are drawn light and under the
            markers, the markers under the Pareto rings
"""
import json
import math
import os
import struct

# a text box may touch another by this much (pixels) before it overlaps:
# matplotlib's boxes are the glyphs' extents, rounded
OVERLAP_TOLERANCE_PX = 0.5
# two metrics joined in one label
JOINERS = (" and ", " / ", " & ", "; ", " or ", " + ")


def _finite(v):
    return isinstance(v, (int, float)) and math.isfinite(v)


def _values(panel, axis):
    out = []
    for s in panel["series"]:
        for p in s["points"]:
            if not (_finite(p["x"]) and _finite(p["y"])):
                continue
            if axis == "x":
                out += [p["x"]] + [v for v in (p["x_min"], p["x_max"]) if _finite(v)]
            else:
                out.append(p["y"])
    if axis == "y":
        out += [h["y"] for h in panel.get("hlines", [])]
    return out


def non_dominated(points):
    """Indices of the points (x, y) that no other point dominates: x and
    y both less or equal, one of them less."""
    keep = []
    for i, (x, y) in enumerate(points):
        if not (_finite(x) and _finite(y)):
            continue
        beaten = False
        for j, (x2, y2) in enumerate(points):
            if j != i and _finite(x2) and _finite(y2) and x2 <= x and y2 <= y and \
                    (x2 < x or y2 < y):
                beaten = True
                break
        if not beaten:
            keep.append(i)
    return keep


def _close(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-300)


def _same_points(a, b):
    """Whether two lists of (x, y) hold the same points (any order)."""
    if len(a) != len(b):
        return False
    rest = [tuple(q) for q in b]
    for p in a:
        hit = next((k for k, q in enumerate(rest) if _close(p[0], q[0]) and
                    _close(p[1], q[1])), None)
        if hit is None:
            return False
        rest.pop(hit)
    return True


def _inside(v, lim):
    lo, hi = min(lim), max(lim)
    tol = 1e-9 * max(abs(lo), abs(hi))
    return lo - tol <= v <= hi + tol


def check_scale(i, panel, rec, problems):
    for axis in ("x", "y"):
        scale = rec[axis]["scale"]
        vals = _values(panel, axis)
        pos = [v for v in vals if v > 0]
        span = max(pos) / min(pos) if pos else 1.0
        if scale == "log":
            if span <= 2.0:
                problems.append(("scale", f"panel {i} {axis}: log axis over values spanning "
                                 f"{span:.3g}× (linear below 2×)"))
            if any(v < 0 for v in vals) or (axis == "x" and any(v == 0 for v in vals)):
                problems.append(("scale", f"panel {i} {axis}: log axis with values ≤ 0"))
            if axis == "y" and any(v == 0 for v in vals):
                floor = rec.get("floor")
                if floor is None or not (0 < floor < min(pos)):
                    problems.append(("scale", f"panel {i} y: zeros on a log axis without a "
                                     f"floor below every positive value (floor {floor})"))
        elif scale != "linear":
            problems.append(("scale", f"panel {i} {axis}: scale {scale!r}"))


def _drawn_y(y, rec):
    return rec["floor"] if rec["y"]["scale"] == "log" and y == 0 else y


def check_limits(i, panel, rec, problems):
    for axis in ("x", "y"):
        lim = rec[axis]["limits"]
        for v in _values(panel, axis):
            drawn = _drawn_y(v, rec) if axis == "y" else v
            if drawn is None or not _inside(drawn, lim):
                problems.append(("limits", f"panel {i} {axis}: value {v:.6g} (drawn at "
                                 f"{drawn}) outside the limits {lim[0]:.6g}…{lim[1]:.6g}"))


def check_drawn_and_pareto(i, panel, rec, problems):
    recorded = {s["index"]: s for s in rec["series"]}
    for k, s in enumerate(panel["series"]):
        pts = [p for p in s["points"] if _finite(p["x"]) and _finite(p["y"])]
        drawn = [(p["x"], _drawn_y(p["y"], rec)) for p in pts]
        r = recorded.get(k, {})
        markers = r.get("points", [])
        if len(markers) != len(drawn) or not all(
                _close(a[0], b[0]) and _close(a[1], b[1]) for a, b in zip(markers, drawn)):
            problems.append(("drawn", f"panel {i} series {s['name']!r}: markers {markers} "
                             f"are not its points {drawn}"))
        rings = r.get("front", [])
        if not s["front"]:
            if rings:
                problems.append(("pareto", f"panel {i} series {s['name']!r}: rings on a "
                                 f"series without a front"))
            continue
        best = non_dominated([(p["x"], p["y"]) for p in pts])
        want = [drawn[j] for j in best]
        if not _same_points(rings, want):
            problems.append(("pareto", f"panel {i} series {s['name']!r}: ringed {rings}, "
                             f"non-dominated {want}"))
        flagged = [j for j, p in enumerate(pts) if p.get("on_front")]
        if sorted(flagged) != sorted(best):
            problems.append(("pareto", f"panel {i} series {s['name']!r}: the data file "
                             f"marks points {flagged} on the front, non-dominated: {best}"))


def check_metric(i, panel, rec, problems):
    metrics = {s["metric"] for s in panel["series"]}
    if metrics - {panel["y_metric"]}:
        problems.append(("metric", f"panel {i}: series of {len(metrics | {panel['y_metric']})}"
                         f" metrics on one y axis: {sorted(metrics | {panel['y_metric']})}"))
    for axis in ("x", "y"):
        label = rec[axis]["label"]
        if label != panel[f"{axis}_metric"]:
            problems.append(("metric", f"panel {i} {axis}: label {label!r} is not the metric "
                             f"{panel[f'{axis}_metric']!r}"))
        joined = [j for j in JOINERS if j in label]
        if joined:
            problems.append(("metric", f"panel {i} {axis}: label {label!r} joins metrics "
                             f"({joined[0].strip()!r})"))


def check_ticks(i, rec, problems):
    for axis in ("x", "y"):
        n = len(rec[axis]["ticks"])
        if n < 2:
            problems.append(("ticks", f"panel {i} {axis}: {n} tick labels (2 at least)"))


def check_layering(i, rec, problems):
    for s in rec["series"]:
        z_pts = s.get("points_zorder")
        z_bar, z_front = s.get("errorbar_zorder"), s.get("front_zorder")
        if z_bar is not None and z_pts is not None and not z_bar < z_pts:
            problems.append(("layering", f"panel {i} series {s['index']}: error bars (zorder "
                             f"{z_bar}) drawn over the markers ({z_pts})"))
        if z_bar is not None and s.get("errorbar_alpha", 1.0) > 0.5:
            problems.append(("layering", f"panel {i} series {s['index']}: error bars opaque "
                             f"(alpha {s.get('errorbar_alpha')})"))
        if z_front is not None and z_pts is not None and not z_pts < z_front:
            problems.append(("layering", f"panel {i} series {s['index']}: Pareto rings "
                             f"(zorder {z_front}) under the markers ({z_pts})"))


def check_overlap(axes, problems):
    w, h = axes["figure"]["width_px"], axes["figure"]["height_px"]
    texts = axes["texts"]
    t = OVERLAP_TOLERANCE_PX
    for a in texts:
        x0, y0, x1, y1 = a["box"]
        if x0 < -t or y0 < -t or x1 > w + t or y1 > h + t:
            problems.append(("overlap", f"{a['role']} {a['text']!r} {a['box']} outside the "
                             f"{w}×{h} figure"))
    for m, a in enumerate(texts):
        for b in texts[m + 1:]:
            dx = min(a["box"][2], b["box"][2]) - max(a["box"][0], b["box"][0])
            dy = min(a["box"][3], b["box"][3]) - max(a["box"][1], b["box"][1])
            if dx > t and dy > t:
                problems.append(("overlap", f"{a['role']} {a['text']!r} and {b['role']} "
                                 f"{b['text']!r} overlap ({dx:.1f}×{dy:.1f} px)"))


def _segment_hits_box(p, q, box):
    """Whether segment p–q enters the box: sampled densely (an independent
    way from the plot code's clipping)."""
    n = 200
    for k in range(n + 1):
        x = p[0] + (q[0] - p[0]) * k / n
        y = p[1] + (q[1] - p[1]) * k / n
        if box[0] < x < box[2] and box[1] < y < box[3]:
            return True
    return False


def check_leaders(axes, problems):
    """A point label's leader line passes through no other text."""
    t = OVERLAP_TOLERANCE_PX
    for a in axes["texts"]:
        if "leader" not in a:
            continue
        p, q = a["leader"]
        for b in axes["texts"]:
            if b is a:
                continue
            x0, y0, x1, y1 = b["box"]
            if _segment_hits_box(p, q, (x0 + t, y0 + t, x1 - t, y1 - t)):
                problems.append(("overlap", f"the leader line of {a['text']!r} crosses "
                                 f"{b['role']} {b['text']!r}"))


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise ValueError(f"{path}: not a PNG")
    return struct.unpack(">II", head[16:24])


def check(data, axes):
    """Every rule on one plot: a list of (rule, what is wrong)."""
    problems = []
    if data.get("format") != "dropref-plot/1" or axes.get("format") != "dropref-plot-axes/1":
        return [("data", f"formats {data.get('format')!r}, {axes.get('format')!r}")]
    if len(data["panels"]) != len(axes["panels"]):
        return [("data", f"{len(data['panels'])} panels in the data, "
                 f"{len(axes['panels'])} drawn")]
    for i, (panel, rec) in enumerate(zip(data["panels"], axes["panels"])):
        check_scale(i, panel, rec, problems)
        check_limits(i, panel, rec, problems)
        check_drawn_and_pareto(i, panel, rec, problems)
        check_metric(i, panel, rec, problems)
        check_ticks(i, rec, problems)
        check_layering(i, rec, problems)
    check_overlap(axes, problems)
    check_leaders(axes, problems)
    return problems


def _read_json(path):
    with open(path) as f:
        return json.load(f)


def check_png(png):
    """The rules on plots/NAME.png from NAME.json and NAME.axes.json."""
    stem = os.path.splitext(png)[0]
    for p in (stem + ".json", stem + ".axes.json"):
        if not os.path.exists(p):
            return [("data", f"{p} is missing")]
    data, axes = _read_json(stem + ".json"), _read_json(stem + ".axes.json")
    problems = check(data, axes)
    size = png_size(png)
    want = (axes["figure"]["width_px"], axes["figure"]["height_px"])
    if size != want:
        problems.append(("data", f"the PNG is {size[0]}×{size[1]}, the record says "
                         f"{want[0]}×{want[1]}"))
    return problems
