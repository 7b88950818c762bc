"""The oracle's knobs: samples per pixel, float against double hits and
Embree's native spheres, threads, layers K, and each effect's cost.
"""
import csv
import os

from . import plots, scenes
from .context import stat
from .document import Comparison, Plot, Section, Table, g
from .runner import Timing, timing


def knobs_scene(ctx):
    """The knob scene at the profile's size (docs in scenes.knobs_scene)."""
    p = ctx.profile
    return ctx.cached("knobs", lambda: ctx.scene(
        "knobs", scenes.knobs_scene(p.knobs_size[0], p.knobs_size[1], p.knobs_droplets)))


def knobs_dict(ctx):
    p = ctx.profile
    return scenes.knobs_scene(p.knobs_size[0], p.knobs_size[1], p.knobs_droplets)


def spp_section(ctx):
    p = ctx.profile
    scene = knobs_scene(ctx)
    sec = Section("oracle-spp", "Oracle: samples per pixel",
                  f"The model backend on the knob scene (`scenes/knobs.json`, "
                  f"{p.knobs_size[0]}×{p.knobs_size[1]}) at spp 1…{p.spp_list[-1]}; the error is "
                  f"the beauty's RMSE against a render at spp {p.spp_reference} (stratified "
                  f"jittered samples, docs/model.md §11). That reference carries its own noise, "
                  f"about the spp-1 error / √{p.spp_reference}, so the last points flatten "
                  f"toward it. Time: the render call (`seconds: render call` of `dropref render`).")
    ctx.render_once(scene, "spp-ref", ["--spp", p.spp_reference])
    jobs = [dict(key=s, scene=scene, out=ctx.exr(f"spp-{s}"), args=["--spp", s],
                 preview=ctx.image(f"spp-{s}") if s == p.spp_list[0] else None)
            for s in p.spp_list]
    runs = ctx.timed(jobs, "spp")
    t = sec.table(Table("oracle_spp", ["spp", "render s", "time / spp 1", "beauty RMSE",
                                       "beauty mean |Δ|", "RMSE × √spp"],
                        caption="error against the converged render; time median [min–max]"))
    fig = plots.Figure("Oracle: samples per pixel (labels: spp)")
    series = fig.panel("render s (median)", f"beauty RMSE vs spp {p.spp_reference}").series(
        "model")
    base = timing(runs[p.spp_list[0]], "render_s").median
    for s in p.spp_list:
        c = ctx.compare(f"spp-{s}", "spp-ref", f"spp-{s}-vs-ref", heatmap=s == p.spp_list[0])
        tm = timing(runs[s], "render_s")
        e = stat(c)
        t.add(s, tm, tm.median / base, e, stat(c, metric="mean_abs"), e * s ** 0.5)
        series.point(s, tm.median, e, (tm.min, tm.max), row=len(t.rows) - 1)
    t.pareto = plots.draw(ctx.plot_path("oracle_spp"), fig).rows("model")
    sec.plot(Plot(ctx.rel(ctx.plot_path("oracle_spp")),
                  "Samples per pixel: error against time, Pareto front ringed"))
    s0, s1 = p.spp_list[0], p.spp_list[-1]
    r0, r1 = t.rows[0], t.rows[-1]
    sec.headline(f"Oracle spp: beauty RMSE {g(r0[3])} at spp {s0}, {g(r1[3])} at spp {s1} "
                 f"({g(r1[2])}× the time); the error falls as 1/√spp (RMSE×√spp "
                 f"{g(r0[5])}…{g(r1[5])}).")
    sec.compare(Comparison(f"spp {s0} against spp {p.spp_reference}",
                           ctx.rel(ctx.image("spp-ref")), ctx.rel(ctx.image(f"spp-{s0}")),
                           ctx.rel(ctx.image(f"spp-{s0}-vs-ref-heatmap")),
                           f"spp {p.spp_reference}", f"spp {s0}"))
    return sec


def trace_bench(ctx):
    """bench_trace's CSV (run once, shared by the intersection and the
    memory tables)."""
    def run():
        path = os.path.join(ctx.work, "bench_trace.csv")
        exe = ctx.bench("trace", "bench_trace")
        ctx.progress("bench_trace " + " ".join(ctx.profile.trace_args))
        import subprocess
        out = ctx.loads.around("bench_trace", lambda: subprocess.run(
            [exe, "--csv", path, "--repeats", str(ctx.profile.repeats)] +
            ctx.profile.trace_args, check=True, capture_output=True, text=True).stdout)
        with open(path) as f:
            rows = list(csv.DictReader(f))
        first = out.splitlines()[0] if out else ""
        return rows, first
    result = ctx.cached("bench_trace", run)
    ctx.loads.reuse("bench_trace")
    return result


def _f(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else float("nan")


def intersection_section(ctx):
    rows, header = trace_bench(ctx)
    sec = Section("oracle-intersection", "Oracle: double against float hits, user geometry "
                  "against Embree's native spheres",
                  "`bench/trace/bench_trace` (" + header + "): random droplets in a cube, "
                  "primary-like rays on one thread. dropref's droplets are Embree user "
                  "geometry intersected in double by our own code (docs/model.md §4); Embree's "
                  "native `RTC_GEOMETRY_TYPE_SPHERE_POINT` is float. The error of the float hit "
                  "is its position against dropref's double hit on the same droplet, in units of "
                  "the radius; rays where the two disagree (hit/miss or droplet) are counted.")
    t = sec.table(Table("oracle_intersection",
                        ["N", "variant", "Mrays/s (K=1)", "Embree B/droplet", "build s",
                         "hit error median (×r)", "hit error max (×r)", "disagreeing rays"],
                        caption="rates median [min–max] of the repeated passes"))
    # one series per N: the two hits of one scene are what trade time for
    # error (across N the scenes differ)
    fig = plots.Figure("Hit position error against time per ray (labels: the hit)")
    panel = fig.panel("µs per ray (median)", "median hit error (× r)",
                      zero_note="0: dropref's double hit (the reference)")
    series = {}
    for r in rows:
        if r["table"] != "native":
            continue
        n = int(r["n"])
        rate = Timing([_f(r, "mrays_k1"), _f(r, "mrays_k1_min"), _f(r, "mrays_k1_max")])
        rate.median = _f(r, "mrays_k1")
        native = "native" in r["variant"]
        med = _f(r, "native_pos_err_median_r") if native else 0.0
        t.add(f"10^{len(str(n)) - 1}", r["variant"], rate, _f(r, "bytes_per_droplet"),
              _f(r, "build_s"), med, _f(r, "native_pos_err_max_r") if native else 0.0,
              int(float(r["disagreeing"] or 0)))
        us = 1.0 / rate.median if rate.median > 0 else float("nan")
        lo = 1.0 / rate.max if rate.max > 0 else us
        hi = 1.0 / rate.min if rate.min > 0 else us
        if n not in series:
            series[n] = panel.series(f"N = {plots.power(n)} droplets", connect=False)
        series[n].point("Embree float" if native else "dropref double", us, med, (lo, hi),
                        row=len(t.rows) - 1)
    natives = [r for r in rows if r["table"] == "native"]
    if natives:
        n = max(int(r["n"]) for r in natives)
        at = {r["variant"]: r for r in natives if int(r["n"]) == n}
        d = next(v for k, v in at.items() if "native" not in k)
        e = next(v for k, v in at.items() if "native" in k)
        sec.headline(f"Float against double hits (10^{len(str(n)) - 1} droplets): Embree's "
                     f"native float spheres trace {g(_f(e, 'mrays_k1') / _f(d, 'mrays_k1'))}× "
                     f"as fast as dropref's double user geometry, with hit errors of "
                     f"{g(_f(e, 'native_pos_err_median_r'))} r (median) and "
                     f"{g(_f(e, 'native_pos_err_max_r'))} r (max) and "
                     f"{int(float(e['disagreeing'] or 0))} disagreeing rays.")
    t.pareto = plots.draw(ctx.plot_path("oracle_intersection"), fig).rows()
    sec.plot(Plot(ctx.rel(ctx.plot_path("oracle_intersection")),
                  "Float native spheres against the double user geometry"))
    return sec


def threads_section(ctx):
    scene = knobs_scene(ctx)
    n = os.cpu_count() or 1
    counts = sorted({1, 2, n} if n >= 2 else {1})
    sec = Section("oracle-threads", "Oracle: threads",
                  f"The knob scene at its own spp with `--threads T` for T = "
                  f"{', '.join(map(str, counts))} (this machine has {n} cores). Every pixel is "
                  f"computed independently of the others (docs/model.md §11), so the images are "
                  f"compared bit for bit: the error is zero or the oracle is broken.")
    jobs = [dict(key=c, scene=scene, out=ctx.exr(f"threads-{c}"), args=["--threads", c])
            for c in counts]
    runs = ctx.timed(jobs, "threads")
    t = sec.table(Table("oracle_threads", ["threads", "render s", "speed-up vs 1 thread",
                                           "max |Δ| vs 1 thread (every layer)"]))
    base = timing(runs[counts[0]], "render_s").median
    for c in counts:
        d = ctx.compare(f"threads-{c}", f"threads-{counts[0]}", f"threads-{c}-vs-1")
        worst = max(stat(d, layer, "all", "max_abs") for layer in d["layers"])
        tm = timing(runs[c], "render_s")
        t.add(c, tm, base / tm.median, worst)
    last = t.rows[-1]
    sec.headline(f"Oracle threads: {last[0]} threads render {g(last[2])}× as fast as 1, "
                 f"bit-identical images (max |Δ| {g(max(r[3] for r in t.rows))}).")
    fig = plots.Figure("Oracle: render time against threads")
    panel = fig.panel("threads", "render s (median)", x_ticks="data")
    measured = panel.series("measured", front=False)
    ideal = panel.series("ideal: 1 thread's time / threads", front=False)
    for c in counts:
        measured.point(c, c, timing(runs[c], "render_s").median, annotate=False)
        ideal.point(c, c, base / c, annotate=False)
    plots.draw(ctx.plot_path("oracle_threads"), fig)
    sec.plot(Plot(ctx.rel(ctx.plot_path("oracle_threads")), "Render time against threads"))
    return sec


def layers_section(ctx):
    p = ctx.profile
    base = knobs_dict(ctx)
    sec = Section("oracle-layers", "Oracle: layers K",
                  f"The knob scene with `render.layers` K = {', '.join(map(str, p.layers_list))} "
                  f"(depth peeling's K peels, docs/model.md §9; env_refraction is off in this "
                  f"scene so every layer is shaded); error: the beauty's RMSE against K = "
                  f"{p.layers_reference}.")
    ref = ctx.scene(f"knobs-layers-{p.layers_reference}",
                    scenes.with_render(base, layers=p.layers_reference))
    ctx.render_once(ref, "layers-ref")
    jobs = []
    for k in p.layers_list:
        path = ctx.scene(f"knobs-layers-{k}", scenes.with_render(base, layers=k))
        jobs.append(dict(key=k, scene=path, out=ctx.exr(f"layers-{k}"),
                         preview=ctx.image(f"layers-{k}") if k == p.layers_list[0] else None))
    runs = ctx.timed(jobs, "layers")
    t = sec.table(Table("oracle_layers", ["K", "render s", "time / K=1", "beauty RMSE",
                                          "beauty max |Δ|"]))
    fig = plots.Figure("Oracle: layers K (labels)")
    series = fig.panel("render s (median)",
                       f"beauty RMSE vs K={p.layers_reference}").series("model")
    t1 = timing(runs[p.layers_list[0]], "render_s").median
    for k in p.layers_list:
        c = ctx.compare(f"layers-{k}", "layers-ref", f"layers-{k}-vs-ref",
                        heatmap=k == p.layers_list[0])
        tm = timing(runs[k], "render_s")
        t.add(k, tm, tm.median / t1, stat(c), stat(c, metric="max_abs"))
        series.point(f"K={k}", tm.median, stat(c), (tm.min, tm.max), row=len(t.rows) - 1)
    t.pareto = plots.draw(ctx.plot_path("oracle_layers"), fig).rows("model")
    sec.plot(Plot(ctx.rel(ctx.plot_path("oracle_layers")),
                  "Layers K: error against time, Pareto front ringed"))
    k0 = p.layers_list[0]
    sec.headline("Oracle layers: beauty RMSE against K = %d: " % p.layers_reference +
                 ", ".join(f"{g(r[3])} at K={r[0]}" for r in t.rows) +
                 f"; K = {t.rows[-1][0]} takes {g(t.rows[-1][2])}× the time of K = {k0}.")
    sec.compare(Comparison(f"K = {k0} against K = {p.layers_reference}",
                           ctx.rel(ctx.image("layers-ref")),
                           ctx.rel(ctx.image(f"layers-{k0}")),
                           ctx.rel(ctx.image(f"layers-{k0}-vs-ref-heatmap")),
                           f"K = {p.layers_reference}", f"K = {k0}"))
    return sec


def effects_section(ctx):
    base = scenes.with_effects(knobs_dict(ctx), env_refraction=True)
    sec = Section("oracle-effects", "Oracle: each effect on and off",
                  "The knob scene with every effect on (env_refraction included), then with "
                  "one effect off at a time, then all off, then its droplets moved behind the "
                  "camera (the same BVH, nothing on screen). An effect that is off is not "
                  "computed (docs/model.md §8): its saving is its cost, and the image error "
                  "(beauty RMSE against all on) is what dropping it gives up. Turning "
                  "env_refraction **off** costs time in this scene: with it on only the first "
                  "layer is shaded (docs/model.md §9), with it off every layer is.\n\n"
                  "That an effect which is off costs nothing shows in the last two rows: with "
                  "every effect off, the droplets cost only what no switch can remove — the "
                  "hits along each ray, the view chord and the layer stack — which the "
                  "difference between \"all off\" and \"droplets out of view\" measures.")
    variants = [("all on", base)]
    for e in scenes.EFFECTS:
        variants.append((f"{e} off", scenes.with_effects(base, **{e: False})))
    variants.append(("all off", scenes.with_effects(base, **{e: False for e in scenes.EFFECTS})))
    variants.append(("all on, droplets out of view", scenes.out_of_view(base)))
    jobs = []
    for i, (name, sc) in enumerate(variants):
        path = ctx.scene(f"effects-{i:02d}", sc)
        jobs.append(dict(key=name, scene=path, out=ctx.exr(f"effects-{i:02d}"),
                         preview=ctx.image(f"effects-{i:02d}") if i in (0, len(variants) - 2)
                         else None))
    runs = ctx.timed(jobs, "effects")
    t = sec.table(Table("oracle_effects", ["variant", "render s", "saving vs all on (s)",
                                           "time / all on", "beauty RMSE vs all on"]))
    all_on = timing(runs["all on"], "render_s")
    # the variants are not a sequence: points without a line between them
    fig = plots.Figure("Oracle: effects switched off (labels) — error against time")
    series = fig.panel("render s (median)", "beauty RMSE vs all on",
                       zero_note="0: all effects on (the reference)").series(
                           "model", connect=False)
    for i, (name, _) in enumerate(variants):
        tm = timing(runs[name], "render_s")
        c = ctx.compare(f"effects-{i:02d}", "effects-00", f"effects-{i:02d}-vs-all",
                        heatmap=i == len(variants) - 2)
        e = stat(c)
        t.add(name, tm, all_on.median - tm.median, tm.median / all_on.median, e)
        if i < len(variants) - 1:
            series.point(name.replace(" off", ""), tm.median, e, (tm.min, tm.max),
                         row=len(t.rows) - 1)
    t.pareto = plots.draw(ctx.plot_path("oracle_effects"), fig).rows("model")
    sec.plot(Plot(ctx.rel(ctx.plot_path("oracle_effects")),
                  "Effects switched off one at a time: error against time"))
    last = len(variants) - 2
    singles = [r for r in t.rows[1:1 + len(scenes.EFFECTS)]]
    dear = max(singles, key=lambda r: r[2])
    off, view = t.rows[-2], t.rows[-1]
    sec.headline(f"Oracle effects: the dearest effect is {dear[0].replace(' off', '')} "
                 f"({g(100 * dear[2] / all_on.median)}% of the render); every effect off "
                 f"takes {g(off[3])}× the time of all on, droplets out of view "
                 f"{g(view[3])}×.")
    sec.compare(Comparison("every effect off against every effect on",
                           ctx.rel(ctx.image("effects-00")), ctx.rel(ctx.image(f"effects-{last:02d}")),
                           ctx.rel(ctx.image(f"effects-{last:02d}-vs-all-heatmap")),
                           "all on", "all off"))
    return sec
