"""How a plot's axes and labels are laid out so it reads at a glance: the
scale rule (log only when the values span more than 2×), limits that hold
every value, ticks with plain labels that do not run into each other, and
point labels placed where they touch no other label and no marker.

Everything here works in display pixels, after matplotlib has laid the
figure out (a label's size is only known then).
"""
import math

# A log axis only pays when its values span more than this factor; below
# it, a log axis shows a sliver of one decade with unreadable minor labels.
LOG_SPAN = 2.0


def finite(values):
    return [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]


def choose_scale(values, zero_floor=False):
    """"log" when every value is positive (zeros allowed when they can be
    drawn on a floor line below the rest) and the positive ones span more
    than LOG_SPAN; "linear" otherwise."""
    vals = finite(values)
    pos = [v for v in vals if v > 0]
    if not pos or any(v < 0 for v in vals) or (not zero_floor and len(pos) < len(vals)):
        return "linear"
    return "log" if max(pos) / min(pos) > LOG_SPAN else "linear"


def zero_floor(values):
    """Where a zero is drawn on a log axis: a quarter of the smallest
    positive value (a line of its own below every other point)."""
    pos = [v for v in finite(values) if v > 0]
    return min(pos) / 4.0 if pos else 1.0


def limits(values, scale):
    """The axis range: every value inside, with a margin for the markers
    and the labels around the outermost points."""
    vals = finite(values)
    if not vals:
        return (0.0, 1.0) if scale == "linear" else (0.1, 10.0)
    lo, hi = min(vals), max(vals)
    if scale == "log":
        f = max(1.12, (hi / lo) ** 0.07)
        return lo / f, hi * f
    if hi == lo:
        d = abs(hi) * 0.1 or 1.0
        return lo - d, hi + d
    pad = (hi - lo) * 0.08
    return lo - pad, hi + pad


# ---- ticks ---------------------------------------------------------------------

SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def decades_only(ticks):
    """Whether ticks are powers of ten reaching 10⁴ or 10⁻³ (then all are
    written as powers: 10³, 10⁴, 10⁵ rather than 1000, 10000, 10⁵)."""
    def power(t):
        e = round(math.log10(t))
        return abs(t - 10.0 ** e) <= 1e-9 * t
    return bool(ticks) and all(t > 0 and power(t) for t in ticks) and \
        (max(ticks) >= 1e4 or min(ticks) <= 1e-3)


def number_text(v, powers=False):
    """A tick's label: the fewest significant digits that give the value
    back, plain decimals from 0.001 to 10⁵, a power of ten outside (or
    everywhere with `powers`)."""
    if v == 0:
        return "0"
    digits = 1
    while digits < 6 and abs(float(f"{v:.{digits}g}") - v) > 1e-9 * abs(v):
        digits += 1
    e = math.floor(math.log10(abs(v)))
    if 1e-3 <= abs(v) < 1e5 and not powers:
        return f"{v:.{max(0, digits - 1 - e)}f}"
    mantissa = float(f"{v:.{digits}g}") / 10.0 ** e
    m = f"{mantissa:.{max(0, digits - 1)}f}"
    return ("−" if v < 0 else "") + ("" if m in ("1", "-1") else m.lstrip("-") + "×") + \
        "10" + str(e).translate(SUPERSCRIPT)


def log_ticks(lo, hi):
    """Ticks of a log axis over [lo, hi]: the sparsest of 10ⁿ, {1, 3}·10ⁿ,
    {1, 2, 5}·10ⁿ, {1…9}·10ⁿ that gives at least 3 ticks, thinned to at
    most 8 by taking every k-th decade."""
    e0, e1 = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    for mantissas in ([1], [1, 3], [1, 2, 5], [1, 1.5, 2, 3, 4, 5, 6, 7, 8, 9]):
        ticks = [m * 10.0 ** e for e in range(e0, e1 + 1) for m in mantissas]
        ticks = [t for t in ticks if lo <= t <= hi]
        if len(ticks) >= 3:
            break
    step = 1
    while len(ticks[::step]) > 8:
        step += 1
    return ticks[::step]


def linear_ticks(lo, hi, integer=False):
    """About 5 ticks on 1, 2, 2.5 or 5 times a power of ten (whole numbers
    when every value is one)."""
    import matplotlib.ticker as mticker
    loc = mticker.MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10], integer=integer)
    return [t for t in loc.tick_values(lo, hi) if lo <= t <= hi]


# ---- boxes -------------------------------------------------------------------

def overlap(a, b, pad=0.0):
    """Whether two boxes (x0, y0, x1, y1) overlap, each grown by pad."""
    return (a[0] - pad < b[2] and b[0] - pad < a[2] and
            a[1] - pad < b[3] and b[1] - pad < a[3])


def inside(a, outer):
    return a[0] >= outer[0] and a[1] >= outer[1] and a[2] <= outer[2] and a[3] <= outer[3]


def box_of(artist, renderer):
    b = artist.get_window_extent(renderer)
    return (b.x0, b.y0, b.x1, b.y1)


# Offsets tried for a point's label, nearest first (points); from the
# third ring on, a thin leader line joins label and point.
RADII_PT = (4, 9, 15, 24, 36, 52)
LEADER_FROM_PT = 15
ANGLES_DEG = (45, 0, 90, 135, 180, -45, -90, -135,
              22.5, 67.5, 112.5, 157.5, -22.5, -67.5, -112.5, -157.5)


def candidate(px, py, w, h, r_px, angle_deg):
    """The box of a w×h label whose near side sits r_px from (px, py) in
    the direction angle_deg, and the alignment that puts it there."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    ax, ay = px + r_px * c, py + r_px * s
    ha = "left" if c > 0.38 else "right" if c < -0.38 else "center"
    va = "bottom" if s > 0.38 else "top" if s < -0.38 else "center"
    x0 = ax if ha == "left" else ax - w if ha == "right" else ax - w / 2
    y0 = ay if va == "bottom" else ay - h if va == "top" else ay - h / 2
    return (x0, y0, x0 + w, y0 + h), ha, va, (r_px * c, r_px * s)


def crosses(p, q, box, pad=0.0):
    """Whether the segment p–q passes through the box grown by pad
    (Liang–Barsky clipping)."""
    x0, y0, x1, y1 = box[0] - pad, box[1] - pad, box[2] + pad, box[3] + pad
    dx, dy = q[0] - p[0], q[1] - p[1]
    t0, t1 = 0.0, 1.0
    for d, lo, hi, start in ((dx, x0, x1, p[0]), (dy, y0, y1, p[1])):
        if d == 0:
            if start < lo or start > hi:
                return False
            continue
        a, b = (lo - start) / d, (hi - start) / d
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
        if t0 > t1:
            return False
    return True


def _distance(box, p):
    dx = max(box[0] - p[0], 0.0, p[0] - box[2])
    dy = max(box[1] - p[1], 0.0, p[1] - box[3])
    return math.hypot(dx, dy)


def place(items, area, obstacles, px_per_pt, lines=(), centres=(), pad=2.0):
    """items: [(w, h, px, py)] label sizes and their points (display
    pixels). Returns per item (box, ha, va, offset in points, leader) or
    None where no candidate fits: a box inside `area` that overlaps no
    obstacle (the markers) and no label placed before it, crosses no
    leader line, and whose own leader line crosses no label. Where it can,
    a label also stays off the plot's `lines` (segments: the fronts'
    staircases, the series' lines) and nearer its own point than any other
    of the `centres` (every marker), so it cannot be read as another
    point's."""
    labels, leaders = [], []
    out = []

    def fits(box, seg, leader, k, strict):
        if not inside(box, area) or any(overlap(box, t, pad) for t in labels + obstacles) \
                or any(crosses(s, e, box, pad) for s, e in leaders):
            return False
        if leader and any(crosses(seg[0], seg[1], t, pad) for t in labels):
            return False
        if strict:
            if any(crosses(s, e, box, 1.0) for s, e in lines):
                return False
            p = (items[k][2], items[k][3])
            own = _distance(box, p)
            if any(_distance(box, q) < own for q in centres
                   if math.hypot(q[0] - p[0], q[1] - p[1]) > 0.5):
                return False
        return True

    for k, (w, h, px, py) in enumerate(items):
        chosen = None
        for strict in (True, False):
            for r_pt in RADII_PT:
                leader = r_pt >= LEADER_FROM_PT
                for a in ANGLES_DEG:
                    box, ha, va, off = candidate(px, py, w, h, r_pt * px_per_pt, a)
                    seg = ((px, py), (px + off[0], py + off[1]))
                    if fits(box, seg, leader, k, strict):
                        chosen = (box, ha, va, (off[0] / px_per_pt, off[1] / px_per_pt),
                                  leader)
                        if leader:
                            leaders.append(seg)
                        break
                if chosen:
                    break
            if chosen:
                break
        if chosen:
            labels.append(chosen[0])
        out.append(chosen)
    return out
