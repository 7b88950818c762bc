"""The method's knobs (the paper's trade): the LOD's Δp, Newton steps of
the entry solve (in C and in GL), interpolated against exact normals,
culling and cascade culling, depth-peeling K.
"""
import json
import math
import os
import subprocess

import numpy

from . import plots, scenes
from .context import stat
from .document import Comparison, Missing, Plot, Section, Table, g
from .oracle import knobs_dict, knobs_scene
from .runner import CommandFailed, timing


def gl_available(ctx):
    """None when the GL backend renders here, else why not (one try)."""
    def probe():
        if "gl" not in ctx.option_values("--backend"):
            return "not built in this tree"
        try:
            ctx.render_once(knobs_scene(ctx), "gl-probe", ["--backend", "gl", "--spp", "1"],
                            preview=False)
            return None
        except CommandFailed as e:
            return "the GL backend cannot run here: " + str(e).split(": ")[-1]
    return ctx.cached("gl-available", probe)


def planes(ctx, exr, channels):
    """The named channels of an EXR as numpy arrays (bench exr_planes)."""
    raw = exr + ".f32"
    out = subprocess.run([ctx.bench("speed_accuracy", "exr_planes"), exr, raw] + channels,
                         check=True, capture_output=True, text=True).stdout
    info = json.loads(out)
    data = numpy.fromfile(raw, dtype=numpy.float32)
    os.remove(raw)
    return data.reshape(len(channels), info["height"], info["width"]).astype(numpy.float64)


def _outline_deviation(ctx, scene, test_exr, reference_exr):
    """Per droplet of the LOD scene (orthographic, none touching): the
    coverage area the test lacks against the reference, Σ(A_ref − A_test)
    over the droplet's own cell of pixels, divided by its perimeter 2πR in
    pixels: the mean distance between the two outlines, in pixels (the
    tessellated polygon lies inside the circle). Returns the list per
    droplet (with its radius in px)."""
    cam = scene["camera"]
    w, h = cam["width"], cam["height"]
    px = cam["ortho_height"] / h  # world units per pixel
    a_test = planes(ctx, test_exr, ["A"])[0]
    a_ref = planes(ctx, reference_exr, ["A"])[0]
    drops = scene["droplets"]
    # each pixel belongs to the nearest droplet centre
    xs = (numpy.arange(w) + 0.5) * px - cam["ortho_height"] * w / h / 2
    ys = cam["ortho_height"] / 2 - (numpy.arange(h) + 0.5) * px
    gx, gy = numpy.meshgrid(xs, ys)
    best = numpy.full((h, w), numpy.inf)
    owner = numpy.zeros((h, w), dtype=int)
    for i, (cx, cy, _, r) in enumerate(drops):
        d = numpy.hypot(gx - cx, gy - cy) - r
        closer = d < best
        best[closer] = d[closer]
        owner[closer] = i
    out = []
    for i, (_, _, _, r) in enumerate(drops):
        mask = owner == i
        deficit = float((a_ref[mask] - a_test[mask]).sum())
        r_px = r / px
        out.append((r_px, deficit / (2 * math.pi * r_px)))
    return out


def lod_section(ctx):
    p = ctx.profile
    w, h = p.lod_size
    base = scenes.lod_scene(w, h)
    sec = Section("method-lod", "Method: LOD Δp (GL tessellation)",
                  f"The GL path on an orthographic grid of droplets of radius 2…{h // 5} px "
                  f"(`scenes/lod-*.json`, {w}×{h}) at Δp = "
                  f"{', '.join(map(str, p.lod_dp))} px (`render.lod_dp`). The outline error is "
                  f"measured from coverage: at spp {p.lod_spp} each pixel's A is the covered "
                  f"fraction, so the area a droplet's tessellated outline lacks against the "
                  f"oracle's (the hemisphere outline, exact in orthographic view), divided by "
                  f"its perimeter, is the mean distance between the two outlines in pixels. The "
                  f"LOD bound is on the **largest** distance (docs/model.md §2): over a sector "
                  f"the sagitta's mean is about ⅔ of its maximum, so a polygon that keeps Δp "
                  f"has a mean deviation ≤ ⅔ Δp — the column to hold the worst droplet to. "
                  f"`edge px` is `dropref compare`'s silhouette deviation between the A > 0.5 "
                  f"masks (whole pixels); at large Δp the culling pass drops the droplets "
                  f"whose diameter is below Δp (method §2), whose outlines are then missing "
                  f"from the GL image. Time: the GL frame at spp 1 (every pass after context "
                  f"creation and shader builds).")
    why = gl_available(ctx)
    if why:
        sec.text(f"GL rows: {why}.")
        return sec
    ref_scene = ctx.scene("lod-ref", base)
    ctx.render_once(ref_scene, "lod-ref", ["--spp", p.lod_spp, "--silhouette", "hemisphere"])
    jobs = []
    for dp in p.lod_dp:
        path = ctx.scene(f"lod-{dp:g}", scenes.with_render(base, lod_dp=dp))
        jobs.append(dict(key=dp, scene=path, out=ctx.exr(f"lod-{dp:g}-spp1"),
                         args=["--backend", "gl", "--spp", "1"]))
    runs = ctx.timed(jobs, "lod")
    t = sec.table(Table("method_lod", ["Δp (px)", "GL frame s", "levels", "bound broken "
                                       "(at the cap)", "mean outline deviation (px)",
                                       "worst droplet (px)", "⅔ Δp", "edge px"],
                        caption="outline error against the bound Δp"))
    fig = plots.Figure("Method: LOD Δp (labels) — outline deviation against GL frame time")
    panel = fig.panel("GL frame s (median)", "outline deviation (px)")
    worst_series = panel.series("worst droplet (mean over its outline)")
    # the same Δp as the worst droplet's point above it: no label of its own
    mean_series = panel.series("all droplets (mean)")
    for dp in p.lod_dp:
        path = ctx.scene(f"lod-{dp:g}", scenes.with_render(base, lod_dp=dp))
        s = ctx.render_once(path, f"lod-{dp:g}", ["--backend", "gl", "--spp", p.lod_spp],
                            preview=dp == p.lod_dp[-1])
        dev = _outline_deviation(ctx, base, ctx.exr(f"lod-{dp:g}"), ctx.exr("lod-ref"))
        total_deficit = sum(d * 2 * math.pi * r for r, d in dev)
        total_perimeter = sum(2 * math.pi * r for r, _ in dev)
        mean = total_deficit / total_perimeter
        worst = max(d for _, d in dev)
        c = ctx.compare(f"lod-{dp:g}", "lod-ref", f"lod-{dp:g}-vs-ref",
                        heatmap=dp == p.lod_dp[-1])
        edge = c["silhouette"]["max_px"] if c.get("silhouette") else float("nan")
        tm = timing(runs[dp], "frame_s")
        levels = f"{s.get('gl_level_min', '?')}..{s.get('gl_level_max', '?')}"
        t.add(dp, tm, levels, s.get("gl_bound_broken", float("nan")), mean, worst,
              2.0 * dp / 3.0, edge)
        worst_series.point(f"Δp={dp:g}", tm.median, worst, (tm.min, tm.max),
                           row=len(t.rows) - 1)
        mean_series.point(f"Δp={dp:g}", tm.median, mean, (tm.min, tm.max),
                          row=len(t.rows) - 1, annotate=False)
    t.pareto = plots.draw(ctx.plot_path("method_lod"), fig).rows(worst_series.name)
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_lod")),
                  "LOD Δp: measured outline deviation against frame time"))
    fig = plots.Figure("Outline deviation against its bound")
    panel = fig.panel("Δp (px)", "outline deviation (px)", x_ticks="data")
    for name, column in (("worst droplet (mean over its outline)", 5),
                         ("all droplets (mean)", 4),
                         ("⅔ Δp (the mean the bound allows)", 6),
                         ("Δp (the bound on the maximum)", 0)):
        series = panel.series(name, front=False)
        for r in t.rows:
            series.point(r[0], r[0], r[column], annotate=False)
    plots.draw(ctx.plot_path("method_lod_bound"), fig)
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_lod_bound")),
                  "Measured outline deviation against Δp and ⅔ Δp"))
    held = [r for r in t.rows if r[5] <= r[6]]
    sec.headline(f"LOD: the worst droplet's mean outline deviation stays within ⅔ Δp at "
                 f"{len(held)} of {len(t.rows)} Δp values (" +
                 ", ".join(f"Δp {r[0]:g}: {g(r[5])} px" for r in t.rows) +
                 f"); GL frame {g(t.rows[0][1].median)} s at Δp {t.rows[0][0]:g}, "
                 f"{g(t.rows[-1][1].median)} s at Δp {t.rows[-1][0]:g}.")
    dp = p.lod_dp[-1]
    sec.compare(Comparison(f"GL at Δp = {dp:g} against the oracle's outline",
                           ctx.rel(ctx.image("lod-ref")), ctx.rel(ctx.image(f"lod-{dp:g}")),
                           ctx.rel(ctx.image(f"lod-{dp:g}-vs-ref-heatmap")),
                           "model (hemisphere outline)", f"GL, Δp = {dp:g}"))
    return sec


def _term_error(c):
    """The largest |Δ| over the four lit term layers: where the entry solve's
    refracted light lands (the direct-lit parts do not depend on it)."""
    return max(stat(c, layer, "all", "max_abs")
               for layer in ("front_diffuse", "front_specular", "back_diffuse", "back_specular"))


def newton_section(ctx):
    p = ctx.profile
    scene = knobs_scene(ctx)
    sec = Section("method-newton", "Method: Newton steps of the entry solve (C and GL)",
                  f"`--entry-iterations K` (the paper's K Newton steps on its quartic) against "
                  f"`exact` (Newton on the unsquared residual to convergence, docs/model.md §6), "
                  f"K = {', '.join(map(str, p.newton_list))}, on the knob scene at spp 1, in "
                  f"each backend against that backend's own exact solve: the error is the "
                  f"largest |Δ| in the four lit term layers (front/back diffuse/specular), "
                  f"where the refracted light lands, and the beauty's RMSE. Time: the model's "
                  f"render call, the GL frame.")
    backends = [("model", [], "render_s")]
    why = gl_available(ctx)
    if why is None:
        backends.append(("gl", ["--backend", "gl"], "frame_s"))
    ks = [str(k) for k in p.newton_list] + ["exact"]
    t = sec.table(Table("method_newton", ["backend", "K", "time s", "time / exact",
                                          "max |Δ| lit terms", "beauty RMSE"]))
    fig = plots.Figure("Method: Newton steps K (labels) — error against time")
    for name, args, field in backends:
        series = fig.panel("model render s (median)" if field == "render_s" else
                           f"{name} frame s (median)", "max |Δ| in the lit term layers",
                           title=name, zero_note="0: the exact solve (the reference)"
                           ).series(name)
        jobs = [dict(key=k, scene=scene, out=ctx.exr(f"newton-{name}-{k}"),
                     args=args + ["--spp", "1", "--entry-iterations", k],
                     preview=ctx.image(f"newton-{name}-{k}") if k in ("1", "exact") else None)
                for k in ks]
        runs = ctx.timed(jobs, f"newton {name}")
        exact = timing(runs["exact"], field).median
        for k in ks:
            c = ctx.compare(f"newton-{name}-{k}", f"newton-{name}-exact",
                            f"newton-{name}-{k}-vs-exact", heatmap=k == "1")
            tm = timing(runs[k], field)
            e = _term_error(c)
            t.add(name, k, tm, tm.median / exact, e, stat(c))
            series.point(k, tm.median, e, (tm.min, tm.max), row=len(t.rows) - 1)
    if why:
        t.add("gl", Missing(why), None, None, None, None)
    for name, _, _ in backends:
        rows = [r for r in t.rows if r[0] == name and r[1] != "exact"]
        sec.headline(f"Newton steps ({name}): beauty RMSE against the exact solve " +
                     ", ".join(f"{g(r[5])} at K={r[1]}" for r in rows) +
                     " (max |Δ| in the lit terms " +
                     ", ".join(f"{g(r[4])}" for r in rows) +
                     f"); K={rows[0][1]} takes {g(rows[0][3])}× the time of the exact solve.")
    t.pareto = plots.draw(ctx.plot_path("method_newton"), fig).rows()
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_newton")),
                  "Newton steps: error in the refracted-light layers against time"))
    sec.compare(Comparison("model: 1 Newton step against the exact solve",
                           ctx.rel(ctx.image("newton-model-exact")),
                           ctx.rel(ctx.image("newton-model-1")),
                           ctx.rel(ctx.image("newton-model-1-vs-exact-heatmap")),
                           "exact", "K = 1"))
    return sec


def normals_section(ctx):
    scene = knobs_scene(ctx)
    sec = Section("method-normals", "Method: interpolated against exact normals (GL)",
                  "The GL path with the paper's interpolated hemisphere normals (default) and "
                  "with the per-fragment sphere normal (`--exact-normal`), both against the "
                  "oracle with the hemisphere outline at spp 1 (pixel centres in both), both "
                  "without the culling pass (`--no-cull`: its artefact is the culling "
                  "section's). The error is measured in the interior mask (a droplet in both "
                  "images, off every coverage edge, dr_compare.h): the outline is the LOD's "
                  "business. What remains with the exact normal is float against double, "
                  "largest in the specular terms of refracted light near grazing entry and "
                  "the caustic, where the entry solve is ill-conditioned (docs/model.md §6).")
    why = gl_available(ctx)
    if why:
        sec.text(f"GL rows: {why}.")
        return sec
    ctx.render_once(scene, "normals-ref", ["--spp", "1", "--silhouette", "hemisphere"])
    jobs = [dict(key="interpolated (paper)", scene=scene, out=ctx.exr("normals-interp"),
                 args=["--backend", "gl", "--spp", "1", "--no-cull"],
                 preview=ctx.image("normals-interp")),
            dict(key="exact (--exact-normal)", scene=scene, out=ctx.exr("normals-exact"),
                 args=["--backend", "gl", "--spp", "1", "--no-cull", "--exact-normal"])]
    runs = ctx.timed(jobs, "normals")
    t = sec.table(Table("method_normals", ["normal", "GL frame s", "interior max |Δ|",
                                           "interior mean |Δ|", "edge px"]))
    fig = plots.Figure("Method: normals (labels) — interior error against GL frame time")
    series = fig.panel("GL frame s (median)", "interior mean |Δ| vs the oracle").series(
        "GL", connect=False)
    for job, name in zip(jobs, ["normals-interp", "normals-exact"]):
        c = ctx.compare(name, "normals-ref", name + "-vs-ref", heatmap=name == "normals-interp")
        tm = timing(runs[job["key"]], "frame_s")
        e = stat(c, mask="interior", metric="mean_abs")
        t.add(job["key"], tm, stat(c, mask="interior", metric="max_abs"), e,
              c["silhouette"]["max_px"] if c.get("silhouette") else float("nan"))
        series.point(job["key"].split(" ")[0], tm.median, e, (tm.min, tm.max),
                     row=len(t.rows) - 1)
    a, b = t.rows
    sec.headline(f"Normals (GL): interior error against the oracle max {g(a[2])} / mean "
                 f"{g(a[3])} with the paper's interpolated normals, {g(b[2])} / {g(b[3])} "
                 f"with --exact-normal, at {g(b[1].median / a[1].median)}× the frame time.")
    t.pareto = plots.draw(ctx.plot_path("method_normals"), fig).rows("GL")
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_normals")), "Normals: error against time"))
    sec.compare(Comparison("GL with interpolated normals against the oracle",
                           ctx.rel(ctx.image("normals-ref")), ctx.rel(ctx.image("normals-interp")),
                           ctx.rel(ctx.image("normals-interp-vs-ref-heatmap")),
                           "model (hemisphere outline)", "GL, interpolated normals"))
    return sec


def culling_section(ctx):
    scene = knobs_scene(ctx)
    sec = Section("method-culling", "Method: culling and cascade culling (GL)",
                  "The GL path with the culling pass and the cascade between peels on and "
                  "off. Artefact pixels: pixels whose beauty differs (|Δ| > 10⁻⁶) from the "
                  "render that culls nothing — the paper's known artefact of testing one "
                  "pixel's depth (droplets that cross an opaque surface, or whose nearest point "
                  "hides behind an opaque edge, docs/model.md §12); the knob scene has droplets "
                  "sunk into the ground for this. The cascade is conservative by design: its "
                  "rows must show 0.")
    why = gl_available(ctx)
    if why:
        sec.text(f"GL rows: {why}.")
        return sec
    variants = [("cull + cascade (default)", []), ("cull, no cascade", ["--no-cascade"]),
                ("cascade, no cull", ["--no-cull"]),
                ("neither", ["--no-cull", "--no-cascade"])]
    jobs = [dict(key=name, scene=scene, out=ctx.exr(f"cull-{i}"),
                 args=["--backend", "gl", "--spp", "1"] + args,
                 preview=ctx.image(f"cull-{i}") if i in (0, 3) else None)
            for i, (name, args) in enumerate(variants)]
    runs = ctx.timed(jobs, "culling")
    t = sec.table(Table("method_culling", ["variant", "GL frame s", "cull ms", "cascade ms",
                                           "draw ms", "kept after culling", "artefact pixels",
                                           "artefact %"]))
    fig = plots.Figure("Method: culling (labels) — artefact pixels against GL frame time")
    series = fig.panel("GL frame s (median)", "artefact pixels (%)",
                       zero_note="0: the same image as culling nothing").series(
                           "GL", connect=False)
    for i, (name, _) in enumerate(variants):
        c = ctx.compare(f"cull-{i}", "cull-3", f"cull-{i}-vs-none", heatmap=i == 0, fail=1e-6)
        over = c["layers"]["beauty"]["all"]["over_fail"]
        pct = c["layers"]["beauty"]["all"]["percent_over_fail"]
        r = runs[name]
        tm = timing(r, "frame_s")
        t.add(name, tm, timing(r, "gl_cull_ms").median, timing(r, "gl_cascade_ms").median,
              timing(r, "gl_draw_ms").median, r[-1].get("gl_kept"), over, pct)
        series.point(name.split(" (")[0], tm.median, pct, (tm.min, tm.max),
                     row=len(t.rows) - 1)
    base, none = t.rows[0], t.rows[3]
    sec.headline(f"Culling (GL): culling and cascade take the frame from "
                 f"{g(none[1].median)} s to {g(base[1].median)} s with {base[6]} artefact "
                 f"pixels ({g(base[7])}%); the cascade alone changes "
                 f"{t.rows[2][6]} pixels.")
    t.pareto = plots.draw(ctx.plot_path("method_culling"), fig).rows("GL")
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_culling")), "Culling: artefacts against time"))
    sec.compare(Comparison("culling on against culling nothing",
                           ctx.rel(ctx.image("cull-3")), ctx.rel(ctx.image("cull-0")),
                           ctx.rel(ctx.image("cull-0-vs-none-heatmap")),
                           "no culling", "culling + cascade"))
    return sec


def peeling_section(ctx):
    p = ctx.profile
    base = knobs_dict(ctx)
    sec = Section("method-peeling", "Method: depth-peeling K (GL)",
                  f"The GL path with `render.layers` K = {', '.join(map(str, p.gl_layers_list))}"
                  f"; error: the beauty's RMSE against the GL path at K = "
                  f"{p.layers_reference} (so float and outline differences stay out of it). "
                  f"Peeling stops at the first empty peel (docs/model.md §12): `peels drawn` "
                  f"says how many ran.")
    why = gl_available(ctx)
    if why:
        sec.text(f"GL rows: {why}.")
        return sec
    ref = ctx.scene(f"knobs-layers-{p.layers_reference}",
                    scenes.with_render(base, layers=p.layers_reference))
    ctx.render_once(ref, "peel-ref", ["--backend", "gl", "--spp", "1"])
    jobs = []
    for k in p.gl_layers_list:
        path = ctx.scene(f"knobs-layers-{k}", scenes.with_render(base, layers=k))
        jobs.append(dict(key=k, scene=path, out=ctx.exr(f"peel-{k}"),
                         args=["--backend", "gl", "--spp", "1"],
                         preview=ctx.image(f"peel-{k}") if k == p.gl_layers_list[0] else None))
    runs = ctx.timed(jobs, "peeling")
    t = sec.table(Table("method_peeling", ["K", "GL frame s", "peels drawn", "draw ms",
                                           "beauty RMSE", "beauty max |Δ|"]))
    fig = plots.Figure("Method: depth-peeling K (labels) — error against GL frame time")
    series = fig.panel("GL frame s (median)",
                       f"beauty RMSE vs K={p.layers_reference}").series("GL")
    for k in p.gl_layers_list:
        c = ctx.compare(f"peel-{k}", "peel-ref", f"peel-{k}-vs-ref",
                        heatmap=k == p.gl_layers_list[0])
        r = runs[k]
        tm = timing(r, "frame_s")
        t.add(k, tm, r[-1].get("gl_peels"), timing(r, "gl_draw_ms").median, stat(c),
              stat(c, metric="max_abs"))
        series.point(f"K={k}", tm.median, stat(c), (tm.min, tm.max), row=len(t.rows) - 1)
    sec.headline("Depth peeling (GL): beauty RMSE against K = %d: " % p.layers_reference +
                 ", ".join(f"{g(r[4])} at K={r[0]}" for r in t.rows) + ".")
    t.pareto = plots.draw(ctx.plot_path("method_peeling"), fig).rows("GL")
    sec.plot(Plot(ctx.rel(ctx.plot_path("method_peeling")), "Peeling K: error against time"))
    k0 = p.gl_layers_list[0]
    sec.compare(Comparison(f"GL, K = {k0} against K = {p.layers_reference}",
                           ctx.rel(ctx.image("peel-ref")), ctx.rel(ctx.image(f"peel-{k0}")),
                           ctx.rel(ctx.image(f"peel-{k0}-vs-ref-heatmap")),
                           f"K = {p.layers_reference}", f"K = {k0}"))
    return sec
