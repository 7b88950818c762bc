"""Backends side by side (time, error against the oracle and against
physics), the scale from 10³ droplets up (10⁷ in the full profile), and
the tracer's memory choices.
"""
import math

from . import plots
from .context import stat
from .document import Comparison, Missing, Plot, Section, Table, g
from .oracle import knobs_scene, trace_bench, _f
from .runner import CommandFailed, Timing, timing
from .variants import variants


def backends_section(ctx):
    p = ctx.profile
    scene = knobs_scene(ctx)
    physics = next(v for v in variants(ctx) if v.role == "physics")
    oracle = next(v for v in variants(ctx) if v.role == "oracle")
    sec = Section("backends", "Backends: time, error against the oracle and against physics",
                  f"Every row of the variant table (`bench/speed_accuracy/variants.py`) on the "
                  f"knob scene at spp {p.backend_spp}. Error against the oracle: the beauty's "
                  f"RMSE against the `{oracle.key}` row; against physics: against the "
                  f"`{physics.key}` row rendered at spp {p.physics_spp}, as RMSE and as mean |Δ|: "
                  f"the RMSE against physics is dominated by the sun's glints on the droplets "
                  f"(the sun's disc has the radiance E/(π sin²θs), about 1.5·10⁴ E; a pixel sample "
                  f"finds a sub-pixel glint by chance), which the mean |Δ| weighs by their "
                  f"area. A row this tree cannot "
                  f"render stays in the table and says so. Frame: the pixel loop (model), every "
                  f"pass after context creation and shader builds (GL); render call: all of "
                  f"`dr_render`.")
    available, missing = [], {}
    for v in variants(ctx):
        why = v.missing(ctx)
        if why is None:
            try:
                ctx.render_once(scene, f"probe-{v.key}", v.args + ["--spp", "1"], preview=False)
            except CommandFailed as e:
                why = "cannot run here: " + str(e).split(": ")[-1]
        if why:
            missing[v.key] = why
        else:
            available.append(v)
    phys_why = missing.get(physics.key)
    if phys_why is None:
        ctx.render_once(scene, "backend-physics-ref", physics.args + ["--spp", p.physics_spp])
    jobs = [dict(key=v.key, scene=scene, out=ctx.exr(f"backend-{v.key}"),
                 args=v.args + ["--spp", p.backend_spp], preview=ctx.image(f"backend-{v.key}"))
            for v in available]
    runs = ctx.timed(jobs, "backends")
    t = sec.table(Table("backends", ["variant", "what", "frame s", "render call s",
                                     "RMSE vs oracle", "interior mean |Δ| vs oracle",
                                     "RMSE vs physics", "mean |Δ| vs physics"]))
    # two panels: the RMSE against the oracle and the mean |Δ| against
    # physics are different metrics
    fig = plots.Figure("Backends (labels): beauty error against frame time")
    vs_oracle = fig.panel("frame s (median)", "beauty RMSE vs the oracle",
                          title=f"against the oracle ({oracle.key})",
                          zero_note="0: the oracle against itself").series(
                              "variants", connect=False)
    vs_physics = fig.panel("frame s (median)",
                           f"beauty mean |Δ| vs physics (spp {p.physics_spp})",
                           title=f"against physics ({physics.key})").series(
                               "variants", connect=False)
    for v in variants(ctx):
        if v.key in missing:
            m = Missing(missing[v.key])
            t.add(v.key, v.title, m, m, m, m, m, m)
            continue
        r = runs[v.key]
        frame, call = timing(r, "frame_s"), timing(r, "render_s")
        if v.key == oracle.key:
            e_oracle, e_int = 0.0, 0.0
        else:
            c = ctx.compare(f"backend-{v.key}", f"backend-{oracle.key}",
                            f"backend-{v.key}-vs-oracle", heatmap=True)
            e_oracle, e_int = stat(c), stat(c, mask="interior", metric="mean_abs")
        if phys_why:
            e_phys = Missing(f"needs the `{physics.key}` row: {phys_why}")
            e_phys_mean = e_phys
        else:
            c = ctx.compare(f"backend-{v.key}", "backend-physics-ref",
                            f"backend-{v.key}-vs-physics", heatmap=v.key == oracle.key)
            e_phys, e_phys_mean = stat(c), stat(c, metric="mean_abs")
        t.add(v.key, v.title, frame, call, e_oracle, e_int, e_phys, e_phys_mean)
        vs_oracle.point(v.key, frame.median, e_oracle, (frame.min, frame.max),
                        row=len(t.rows) - 1)
        if not phys_why:
            # the plot takes the mean |Δ|: the RMSE against physics is the glints'
            vs_physics.point(v.key, frame.median, e_phys_mean, (frame.min, frame.max),
                             row=len(t.rows) - 1)
    if phys_why:
        fig.panels.pop()
    # ★: the front against the oracle (the table's first error column)
    t.pareto = plots.draw(ctx.plot_path("backends"), fig).rows(panel=0)
    sec.plot(Plot(ctx.rel(ctx.plot_path("backends")),
                  "Backends: beauty RMSE against the oracle (left) and mean |Δ| against physics "
                  "(right, where built) against the frame time, each panel's Pareto front "
                  "ringed"))
    for v in available:
        if v.key != oracle.key:
            sec.compare(Comparison(f"{v.key} against the oracle",
                                   ctx.rel(ctx.image(f"backend-{oracle.key}")),
                                   ctx.rel(ctx.image(f"backend-{v.key}")),
                                   ctx.rel(ctx.image(f"backend-{v.key}-vs-oracle-heatmap")),
                                   oracle.key, v.key))
    if phys_why is None:
        sec.compare(Comparison("the oracle against physics",
                               ctx.rel(ctx.image("backend-physics-ref")),
                               ctx.rel(ctx.image(f"backend-{oracle.key}")),
                               ctx.rel(ctx.image(f"backend-{oracle.key}-vs-physics-heatmap")),
                               f"{physics.key}, spp {p.physics_spp}", oracle.key))
    for key, why in missing.items():
        sec.text(f"**{key}**: {why}.")
    model_row = next((r for r in t.rows if r[0] == oracle.key), None)
    for r in t.rows:
        if r[0] == oracle.key or isinstance(r[2], Missing) or model_row is None:
            continue
        sec.headline(f"Backends: {r[0]} renders the knob scene's frame in {g(r[2].median)} s "
                     f"against the oracle's {g(model_row[2].median)} s (render call "
                     f"{g(r[3].median)} s against {g(model_row[3].median)} s), beauty RMSE "
                     f"{g(r[4])} against the oracle"
                     + (f", mean |Δ| {g(r[7])} against physics (the oracle's "
                        f"{g(model_row[7])})." if not isinstance(r[7], Missing) else "."))
    for key, why in missing.items():
        sec.headline(f"Backends: {key} — {why}.")
    return sec


def _power(n):
    return f"10^{int(round(math.log10(n)))}"


def scale_section(ctx):
    p = ctx.profile
    w, h = p.scale_size
    sec = Section("scale", "Scale: droplet counts",
                  f"The built-in demo (`dropref render --demo --droplets N --width {w} "
                  f"--height {h} --spp 1`: a tyre's splash, docs/scene.md) with N droplets: "
                  f"the BVH build, the memory per droplet (Embree's peak over N — during the "
                  f"build, above what the finished BVH holds, which the tracer-memory table "
                  f"gives — plus the scene's 32 bytes per droplet; the process's peak RSS "
                  f"over N) and the frame "
                  f"time per backend (at small N the BVH of the demo's tyre and ground, about "
                  f"1 MiB, dominates the bytes per droplet). The model runs with both BVH "
                  f"layouts "
                  f"(`--tracer-memory fast|small`, the same image); the GL rows to "
                  f"{_power(p.scale_gl[-1])} (llvmpipe's tessellator is slow on a CPU, "
                  f"platform notes).")
    rows = [("model, fast BVH", ["--backend", "model", "--tracer-memory", "fast"], p.scale_model),
            ("model, small BVH", ["--backend", "model", "--tracer-memory", "small"],
             p.scale_model)]
    missing = []
    for v in variants(ctx):
        if v.role == "oracle":
            continue
        why = v.missing(ctx)
        if why:
            missing.append((v.key, why))
        else:
            rows.append((v.key, v.args, p.scale_gl))
    t = sec.table(Table("scale", ["N", "variant", "frame s", "render call s", "BVH build s",
                                  "Embree peak MiB", "B/droplet (Embree + 32)",
                                  "peak RSS MiB", "RSS B/droplet"]))
    series = {}
    for n in sorted({n for _, _, ns in rows for n in ns}):
        jobs = [dict(key=name, scene="--demo", out=ctx.exr(f"scale-{i}"),
                     args=args + ["--droplets", n, "--width", w, "--height", h, "--spp", "1"])
                for i, (name, args, ns) in enumerate(rows) if n in ns]
        try:
            runs = ctx.timed(jobs, f"scale N={_power(n)}")
        except CommandFailed as e:
            for job in jobs:
                t.add(_power(n), job["key"], *[Missing("failed: " + str(e)[-120:])] * 7)
            continue
        for job in jobs:
            r = runs[job["key"]]
            frame = timing(r, "frame_s")
            embree = timing(r, "embree_peak_mib").median
            rss = timing(r, "process_rss_mib").median
            per = (embree * 2**20 / n + 32) if math.isfinite(embree) else float("nan")
            t.add(_power(n), job["key"], frame, timing(r, "render_s"), timing(r, "bvh_s"),
                  embree, per, rss, rss * 2**20 / n)
            series.setdefault(job["key"], {})[n] = (frame.median, per, timing(r, "bvh_s").median)
    for key, why in missing:
        t.add("–", key, *[Missing(why)] * 7)
    ns = sorted({n for s in series.values() for n in s})
    for key in ("model, fast BVH", "model, small BVH"):
        if key in series and series[key]:
            n = max(series[key])
            frame, per, bvh = series[key][n]
            sec.headline(f"Scale ({key}): {_power(n)} droplets: frame {g(frame)} s, BVH "
                         f"build {g(bvh)} s, {g(per)} bytes per droplet (Embree's peak + 32).")
    # the title says the range this run measured, not the one planned
    sec.title = (f"Scale: {plots.power(ns[0])} … {plots.power(ns[-1])} droplets" if ns else
                 "Scale: no droplet count measured")
    fig = plots.Figure("Frame time against droplet count")
    panel = fig.panel("droplets N", "frame s (median)", x_ticks="data")
    for key, s in series.items():
        line = panel.series(key, front=False)
        for n in sorted(s):
            line.point(_power(n), n, s[n][0], annotate=False)
    plots.draw(ctx.plot_path("scale_frame"), fig)
    sec.plot(Plot(ctx.rel(ctx.plot_path("scale_frame")), "Frame time per backend against N"))
    fig = plots.Figure("Memory per droplet against droplet count")
    panel = fig.panel("droplets N", "bytes per droplet", x_ticks="data")
    panel.hline(64, "64 B")
    for key, s in series.items():
        if key.startswith("model"):
            line = panel.series(key, front=False)
            for n in sorted(s):
                line.point(_power(n), n, s[n][1], annotate=False)
    plots.draw(ctx.plot_path("scale_memory"), fig)
    sec.plot(Plot(ctx.rel(ctx.plot_path("scale_memory")),
                  "Bytes per droplet (Embree's peak + 32 B of scene data) against N"))
    return sec


def memory_section(ctx):
    rows, header = trace_bench(ctx)
    sec = Section("tracer-memory", "Tracer memory: bytes per droplet against ray speed",
                  "`bench/trace/bench_trace`'s memory table (" + header + "): the choices of "
                  "`dr_tracer_desc` (include/dropref/dr_trace.h) — the droplets copied or "
                  "borrowed, Embree's compact scene flag, build quality, several neighbours "
                  "per Embree primitive — each with its bytes per droplet (Embree's + the "
                  "tracer's copy + the cluster order) and ray speed. `dropref render "
                  "--tracer-memory fast` is \"borrow\", `small` is \"borrow + clusters of "
                  "4\"; both keep the scene's 32 bytes per droplet.")
    t = sec.table(Table("tracer_memory", ["N", "choice", "B/droplet", "B/droplet + scene 32",
                                          "build s", "Mrays/s K=1", "Mrays/s K=4",
                                          "speed K=1 / copy"]))
    largest = max((int(x["n"]) for x in rows if x["table"] == "memory"), default=0)
    fig = plots.Figure(f"Tracer memory choices at {plots.power(largest)} droplets (labels): "
                       "bytes against time per ray")
    choices = fig.panel("µs per ray, K=1 (median)",
                        "bytes per droplet (with the scene's 32)").series(
                            f"N = {plots.power(largest)}", connect=False)
    base = {}
    for r in rows:
        if r["table"] != "memory":
            continue
        n = int(r["n"])
        k1 = Timing([_f(r, "mrays_k1_min"), _f(r, "mrays_k1_max")])
        k1.median = _f(r, "mrays_k1")
        k4 = Timing([_f(r, "mrays_k4_min"), _f(r, "mrays_k4_max")])
        k4.median = _f(r, "mrays_k4")
        base.setdefault(n, k1.median)
        b = _f(r, "bytes_per_droplet")
        borrowed = r["variant"].startswith("borrow")
        t.add(_power(n), r["variant"], b, b + 32 if borrowed else b, _f(r, "build_s"), k1, k4,
              k1.median / base[n])
        if n == largest:
            us = 1.0 / k1.median
            choices.point(r["variant"].replace("borrow + ", "").replace("clusters of ", "×"),
                          us, b + 32 if borrowed else b,
                          (1.0 / k1.max if k1.max > 0 else us,
                           1.0 / k1.min if k1.min > 0 else us), row=len(t.rows) - 1)
    big = [r for r in t.rows if r[0] == _power(max(int(x["n"]) for x in rows
                                                   if x["table"] == "memory"))]
    fast = next((r for r in big if r[1] == "borrow"), None)
    small = next((r for r in big if r[1] == "borrow + clusters of 4"), None)
    if fast and small:
        sec.headline(f"Tracer memory ({fast[0]} droplets): the small BVH holds "
                     f"{g(small[3])} bytes per droplet with the scene's 32 (fast: "
                     f"{g(fast[3])}) and traces {g(small[5].median / fast[5].median)}× as fast "
                     f"(K=1).")
    t.pareto = plots.draw(ctx.plot_path("tracer_memory"), fig).rows()
    sec.plot(Plot(ctx.rel(ctx.plot_path("tracer_memory")),
                  "Memory against ray time, Pareto front ringed (largest N)"))
    return sec
