#!/usr/bin/env python3
"""Holds the speed–accuracy report's plots to their data (plot_rules.py).

  check_plots.py report DIR [MIN_PLOTS]
      every DIR/plots/*.png of a report folder (bench/report -o DIR):
      its data file, its axes record and every rule
  check_plots.py selftest REPORT_SCRIPT OUT_DIR
      draws plots with the report's own code (bench/speed_accuracy/plots.py)
      from data made to be hard to lay out — the shapes of the report's
      plots at their worst (a 1 % time range, eleven long labels in a
      cluster, error bars wider than the differences, zeros, two metrics,
      two panels) and seeded random ones — and checks each; then the
      negative controls: plots the test draws itself with matplotlib, each
      breaking one rule the way the report's plots once did, which the
      check must reject, naming that rule.

The plots need Debian's python3-matplotlib: where this interpreter has
none, the selftest runs again under the interpreter of REPORT_SCRIPT's #!
line, and skips (exit 77, with the reason) where that has none either.
"""
import glob
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plot_rules  # noqa: E402

SKIP = 77


def report(directory, min_plots=1):
    pngs = sorted(glob.glob(os.path.join(directory, "plots", "*.png")))
    failed = 0
    for png in pngs:
        problems = plot_rules.check_png(png)
        name = os.path.relpath(png, directory)
        if problems:
            failed += 1
            print(f"FAIL {name}:")
            for rule, what in problems:
                print(f"  [{rule}] {what}")
        else:
            print(f"ok   {name}")
    print(f"{len(pngs)} plots (at least {min_plots} expected), {failed} failing")
    return 0 if pngs and len(pngs) >= min_plots and not failed else 1


# ---- the selftest: hard cases drawn by the report's code ------------------------

def hard_cases(plots):
    """(name, plots.Figure) drawn with the report's code: each must pass."""
    cases = []
    f = plots.Figure("threads: a 1 % range")
    panel = f.panel("threads", "render s (median)", x_ticks="data")
    m = panel.series("measured", front=False)
    m.point(1, 1, 0.0807, annotate=False)
    m.point(2, 2, 0.0800, annotate=False)
    cases.append(("narrow-range", f))

    f = plots.Figure("one thread count: one point")
    panel = f.panel("threads", "render s (median)", x_ticks="data")
    panel.series("measured", front=False).point(1, 1, 0.3, annotate=False)
    cases.append(("one-point", f))

    f = plots.Figure("eleven long labels in a cluster, zeros, wide bars")
    s = f.panel("render s (median)", "beauty RMSE vs all on",
                zero_note="0: all effects on (the reference)").series("model", connect=False)
    names = ["all on", "front_diffuse", "front_specular", "back_diffuse", "back_specular",
             "light_refraction", "fresnel", "absorption", "env_reflection", "env_refraction",
             "all"]
    for i, n in enumerate(names):
        x = 0.150 + 0.0004 * i
        s.point(n, x, 0.0 if i == 0 else 0.02 * (1 + i % 3), (x * 0.8, x * 1.3), row=i)
    cases.append(("cluster", f))

    f = plots.Figure("two panels, two metrics")
    for metric in ("beauty RMSE vs the oracle", "beauty mean |Δ| vs physics"):
        s = f.panel("frame s (median)", metric, title=metric).series("variants", connect=False)
        for i, (key, t, e) in enumerate((("model", 0.9, 0.0), ("gl-tessellation", 0.25, 0.04),
                                         ("gl-impostor", 0.26, 0.01), ("physical", 40, 0.3))):
            s.point(key, t, e + (0.02 if "physics" in metric else 0), (t * 0.9, t * 1.1), row=i)
    cases.append(("two-panels", f))

    f = plots.Figure("two series at the same times, bars wider than the differences")
    panel = f.panel("GL frame s (median)", "outline deviation (px)")
    worst, mean = panel.series("worst"), panel.series("mean")
    for i, (dp, t) in enumerate(((0.125, 0.25), (0.5, 0.22), (2, 0.26), (8, 0.21))):
        worst.point(f"Δp={dp:g}", t, 0.35 * dp, (0.15, 0.3), row=i)
        mean.point(f"Δp={dp:g}", t, 0.2 * dp, (0.15, 0.3), row=i, annotate=False)
    cases.append(("lod", f))

    f = plots.Figure("zeros on a linear axis")
    s = f.panel("GL frame s (median)", "artefact pixels (%)",
                zero_note="0: the same image as culling nothing").series("GL", connect=False)
    for i, (n, t, e) in enumerate((("cull + cascade", 0.20, 0.4), ("cull, no cascade", 0.21, 0.4),
                                   ("cascade, no cull", 0.22, 0.0), ("neither", 0.23, 0.0))):
        s.point(n, t, e, (t - 0.05, t + 0.05), row=i)
    cases.append(("culling", f))

    # more labels than room: numbered, with the key beside the legend
    f = plots.Figure("twenty long labels on one spot")
    s = f.panel("render s (median)", "beauty RMSE").series("model", connect=False)
    for i in range(20):
        s.point(f"a long label number {i}", 0.15 * (1 + 1e-4 * i), 0.1, row=i)
    s.point("far right", 15.0, 0.001, row=20)
    s.point("far left", 0.0015, 1.0, row=21)
    cases.append(("crowded", f))

    rng = random.Random(20240611)
    words = ["K=1", "spp 64", "fresnel", "gl-impostor", "borrow + compact", "Δp=0.125", "exact",
             "light_refraction", "10^5", "all off"]
    for seed in range(12):
        f = plots.Figure(f"random case {seed}")
        panels = rng.choice([1, 1, 2])
        for pi in range(panels):
            panel = f.panel("time s (median)", f"error {pi}",
                            zero_note="0: the reference" if rng.random() < 0.5 else None)
            for si in range(rng.choice([1, 2, 3])):
                s = panel.series(f"series {si}", connect=rng.random() < 0.5)
                x0, xspan = 10 ** rng.uniform(-3, 1), 10 ** rng.uniform(0.004, 3)
                y0, yspan = 10 ** rng.uniform(-5, 0), 10 ** rng.uniform(0.004, 4)
                for k in range(rng.randint(1, 9)):
                    x = x0 * xspan ** rng.random()
                    y = 0.0 if rng.random() < 0.1 else y0 * yspan ** rng.random()
                    s.point(rng.choice(words), x, y, (x * 0.9, x * 1.15), row=k)
        cases.append((f"random-{seed}", f))
    return cases


# ---- the negative controls: plots drawn by the test itself ------------------------

def _bad_figure(plots, plot_data, plot_record, out, name, data, draw):
    """Draws a bad plot with matplotlib (`draw(fig, ax)`), records it with
    the report's recorder and stores its true data beside it."""
    import matplotlib.pyplot as plt
    png = os.path.join(out, name + ".png")
    data_path, axes_path = plots.paths(png)
    plot_data.write(data_path, data)
    fig, ax = plt.subplots(figsize=(7.2, 4.4), dpi=100)
    ax.set_gid("panel:0")
    draw(fig, ax)
    fig.savefig(png)
    plot_record.write(axes_path, fig)
    plt.close(fig)
    return png


def negative_controls(plots, plot_data, plot_record, out):
    """(name, the rule it breaks, PNG)."""
    made = []

    def series_plot(ax, pts, k=0, rings=(), bars=None, label_offsets=None):
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        if bars:
            c = ax.errorbar(xs, ys, xerr=bars, fmt="none", elinewidth=2, zorder=5)
            for coll in c.lines[2]:
                coll.set_gid(f"errorbar:{k}")
        ax.plot(xs, ys, "o", gid=f"points:{k}", zorder=3)
        if rings:
            ax.plot([pts[i][0] for i in rings], [pts[i][1] for i in rings], "o", mfc="none",
                    ms=11, gid=f"front:{k}", zorder=4)
        for i, off in enumerate(label_offsets or []):
            ax.annotate(f"label {i}", pts[i], xytext=off, textcoords="offset points",
                        gid="label")

    # 1. the old threads plot: log axes over 0.080…0.081 s
    d = plots.Figure("threads")
    s = d.panel("threads", "render s (median)").series("measured", front=False)
    s.point(1, 1, 0.0807, annotate=False)
    s.point(2, 2, 0.0800, annotate=False)

    def draw(fig, ax):
        series_plot(ax, [(1, 0.0807), (2, 0.0800)])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("threads")
        ax.set_ylabel("render s (median)")
    made.append(("log axes over a 1 % range", "scale",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-scale", d, draw)))

    # 2. limits that cut a point off
    pts = [(0.1, 0.5), (0.2, 0.3), (0.4, 0.1)]
    d = plots.Figure("limits")
    s = d.panel("time s", "error").series("a")
    for i, (x, y) in enumerate(pts):
        s.point(i, x, y, annotate=False)

    def draw(fig, ax):
        series_plot(ax, pts, rings=(0, 1, 2))
        ax.set_xlim(0.05, 0.3)
        ax.set_xlabel("time s")
        ax.set_ylabel("error")
    made.append(("a point outside the limits", "limits",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-limits", d, draw)))

    # 3. the old labels: the same offset for points close together
    pts = [(0.20, 0.30), (0.201, 0.301), (0.30, 0.10)]
    d = plots.Figure("labels")
    s = d.panel("time s", "error").series("a")
    for i, (x, y) in enumerate(pts):
        s.point(f"label {i}", x, y)

    def draw(fig, ax):
        series_plot(ax, pts, rings=(0, 2), label_offsets=[(4, 4)] * 3)
        ax.set_xlabel("time s")
        ax.set_ylabel("error")
    made.append(("labels at one fixed offset", "overlap",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-overlap", d, draw)))

    # 4. the old backends plot: two metrics on one y axis
    d = plots.Figure("metrics")
    panel = d.panel("frame s", "beauty error")
    a = panel.series("RMSE vs the oracle", metric="beauty RMSE vs the oracle")
    b = panel.series("mean |Δ| vs physics", metric="beauty mean |Δ| vs physics")
    a.point("gl", 0.2, 0.05, annotate=False)
    b.point("gl", 0.2, 0.3, annotate=False)

    def draw(fig, ax):
        series_plot(ax, [(0.2, 0.05)], k=0, rings=(0,))
        series_plot(ax, [(0.2, 0.3)], k=1, rings=(0,))
        ax.set_xlabel("frame s")
        ax.set_ylabel("RMSE vs the oracle / mean |Δ| vs physics")
    made.append(("two metrics on one axis", "metric",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-metric", d, draw)))

    # 5. a ring on a dominated point, none on a non-dominated one
    pts = [(0.1, 0.5), (0.2, 0.6), (0.4, 0.1)]
    d = plots.Figure("front")
    s = d.panel("time s", "error").series("a")
    for i, (x, y) in enumerate(pts):
        s.point(i, x, y, annotate=False)

    def draw(fig, ax):
        series_plot(ax, pts, rings=(0, 1))
        ax.set_xlabel("time s")
        ax.set_ylabel("error")
    made.append(("the wrong points ringed", "pareto",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-pareto", d, draw)))

    # 6. the old error bars: heavy, opaque, over the points
    pts = [(0.20, 0.3), (0.22, 0.2), (0.24, 0.1)]
    d = plots.Figure("bars")
    s = d.panel("time s", "error").series("a")
    for i, (x, y) in enumerate(pts):
        s.point(i, x, y, (x - 0.1, x + 0.1), annotate=False)

    def draw(fig, ax):
        series_plot(ax, pts, rings=(0, 1, 2), bars=[[0.1] * 3, [0.1] * 3])
        ax.set_xlabel("time s")
        ax.set_ylabel("error")
    made.append(("error bars over the front", "layering",
                 _bad_figure(plots, plot_data, plot_record, out, "bad-layering", d, draw)))
    return made


def selftest(report_script, out):
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        with open(report_script) as f:
            python = f.readline()[2:].strip().split()[0]
        if os.path.realpath(python) == os.path.realpath(sys.executable) or \
                subprocess.run([python, "-c", "import matplotlib"],
                               capture_output=True).returncode != 0:
            print(f"SKIP: neither {sys.executable} nor {python} has matplotlib (Debian: "
                  f"python3-matplotlib; .ci/install-deps installs it)")
            return SKIP
        return subprocess.run([python, os.path.abspath(__file__), "selftest", report_script,
                               out]).returncode
    sys.path.insert(0, os.path.dirname(os.path.abspath(report_script)))
    from speed_accuracy import plot_data, plot_record, plots
    os.makedirs(out, exist_ok=True)
    failed = 0
    cases = hard_cases(plots)
    for name, figure in cases:
        png = os.path.join(out, name + ".png")
        plots.draw(png, figure)
        problems = plot_rules.check_png(png)
        print(("ok   " if not problems else "FAIL ") + name + ".png")
        for rule, what in problems:
            print(f"  [{rule}] {what}")
        failed += bool(problems)
    print(f"{len(cases)} plots drawn by the report's code, {failed} failing (0 expected)")
    controls = negative_controls(plots, plot_data, plot_record, out)
    missed = 0
    for what, rule, png in controls:
        problems = plot_rules.check_png(png)
        rules = sorted({r for r, _ in problems})
        caught = rule in rules
        missed += not caught
        print(f"negative control {os.path.basename(png)} ({what}): rejected for "
              f"{', '.join(rules) or 'nothing'}; {rule} expected: "
              f"{'caught' if caught else 'MISSED'}")
        for r, text in problems:
            if r == rule:
                print(f"  [{r}] {text}")
                break
    print(f"{len(controls)} negative controls, {missed} missed (0 expected)")
    ok = failed == 0 and missed == 0
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def main(argv):
    if len(argv) >= 3 and argv[1] == "report":
        return report(argv[2], int(argv[3]) if len(argv) > 3 else 1)
    if len(argv) == 4 and argv[1] == "selftest":
        return selftest(argv[2], argv[3])
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
