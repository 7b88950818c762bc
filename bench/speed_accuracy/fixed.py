"""Fixed costs: what a one-droplet render (640×480; 64×48 in the tiny
profile) spends outside its pixel loop — process start-up, the scene, the
set-up, writing the EXR (and the PNG preview) — measured as a ratio to the
pixel loop.
"""
from .document import Missing, Section, Table, g
from .runner import Dropref, Timing, read_stats, timing


def fixed_section(ctx, baseline=None):
    p = ctx.profile
    w, h = p.fixed_size
    sec = Section("fixed-costs", f"Fixed costs: a one-droplet {w}×{h} render",
                  f"`dropref render --demo --droplets 1 --width {w} --height {h}` (the demo's "
                  f"ground, tyre and sky around one droplet, its 4 spp, every core), "
                  f"{p.fixed_repeats} runs each, interleaved. wall: the process as the shell "
                  f"sees it; pixels: the render's own pixel loop; scene, render call, write and "
                  f"command: the `seconds:` line of the summary. Start-up: `dropref --version`. "
                  f"The ratio wall / pixels is what the fixed costs multiply a small render by."
                  + (" The baseline rows are another build of dropref, run in the same rounds."
                     if baseline else ""))
    builds = [("this tree", ctx.dropref)]
    if baseline:
        builds.append(("baseline", Dropref(baseline, ctx.work, ctx.progress)))
    configs = [("EXR", []), ("EXR + PNG preview", ["--preview", None])]
    samples = {}
    versions = {}
    tags = {(b, c): f"fixed-{i}-{j}" for i, (b, _) in enumerate(builds)
            for j, (c, _) in enumerate(configs)}
    total = p.fixed_repeats * len(builds) * (1 + len(configs))
    done = 0
    for r in range(p.fixed_repeats):
        for bname, d in builds:
            done += 1
            ctx.progress(f"fixed costs round {r + 1}/{p.fixed_repeats}: {bname}, start-up "
                         f"(run {done} of {total})")
            _, _, wall, _ = ctx.loads.around(f"fixed costs: {bname} --version",
                                             lambda: d.run(["--version"]))
            versions.setdefault(bname, []).append(wall)
            for cname, extra in configs:
                key = (bname, cname)
                tag = tags[key]
                args = ["render", "--demo", "--droplets", "1", "--width", w, "--height", h,
                        "-o", ctx.exr(tag)]
                args += [ctx.image(tag) if a is None else a for a in extra]
                args, stats_path = d.render_argv(args)
                done += 1
                ctx.progress(f"fixed costs round {r + 1}/{p.fixed_repeats}: {bname}, {cname} "
                             f"(run {done} of {total})")
                _, out, wall, rss = ctx.loads.around(f"fixed costs: {bname}, {cname}",
                                                     lambda: d.run(args))
                s = read_stats(stats_path)
                s["wall"] = wall
                samples.setdefault(key, []).append(s)
    t = sec.table(Table("fixed_costs", ["build", "outputs", "wall s", "pixels s", "scene s",
                                        "render call s", "write s", "command s",
                                        "wall − pixels s", "wall / pixels"]))
    for (bname, cname), runs in samples.items():
        wall = timing(runs, "wall")
        pixels = timing(runs, "pixels_s")
        over = Timing([r["wall"] - r["pixels_s"] for r in runs if "pixels_s" in r])
        ratio = Timing([r["wall"] / r["pixels_s"] for r in runs if r.get("pixels_s")])
        cells = [timing(runs, f) if timing(runs, f).values else Missing("not printed")
                 for f in ("scene_s", "render_s", "write_s", "command_s")]
        t.add(bname, cname, wall, pixels, *cells, over, ratio)
    for row in t.rows:
        sec.headline(f"Fixed costs ({row[0]}, {row[1]}): wall {g(row[2].median)} s for a "
                     f"{g(row[3].median)} s pixel loop — {g(row[9].median)}× the render, "
                     f"{g(row[8].median)} s outside it" +
                     (f" (write {g(row[6].median)} s)." if isinstance(row[6], Timing) else "."))
    for bname, walls in versions.items():
        v = Timing(walls)
        t.add(bname, "start-up only (`dropref --version`)", v, None, None, None, None, None,
              None, None)
    return sec
