"""Running `dropref`: renders timed in repeated, interleaved rounds,
comparisons, and the figures they write as data (`render --stats`,
`compare --json`, `backends --json`; never the human summary).

Every timing is the median of `repeats` runs with its min and max. The
runs of the variants of one table are interleaved (round 1 of every
variant, then round 2, ...), so a slow minute on a shared machine spreads
over all of them instead of landing on one: the ratios of a table are
measured in the same run.
"""
import json
import os
import shlex
import statistics
import subprocess
import time


class CommandFailed(RuntimeError):
    """A dropref command that exited non-zero, with its command line and
    what it printed."""

    def __init__(self, argv, code, output):
        self.argv = argv
        self.code = code
        self.output = output
        last = output.strip().splitlines()[-1] if output.strip() else ""
        super().__init__(f"exit {code}: {shlex.join(argv)}: {last}")


class Dropref:
    """The dropref executable and where its outputs go."""

    def __init__(self, exe, work_dir, progress=None):
        self.exe = os.path.abspath(exe)
        self.work = work_dir
        self.progress = progress or (lambda text: None)
        self.commands = 0

    # ---- running -----------------------------------------------------------

    def run(self, args, check=True, accept=(0,)):
        """Runs `dropref ARGS`; returns (exit code, output, wall seconds,
        peak RSS in MiB of that process)."""
        argv = [self.exe] + [str(a) for a in args]
        start = time.monotonic()
        proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        out = proc.stdout.read()
        proc.stdout.close()
        # reaped here, not by Popen: wait4's resource usage is this child's
        # own (ru_maxrss in KiB)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        rss = usage.ru_maxrss / 1024.0
        self.commands += 1
        if check and proc.returncode not in accept:
            raise CommandFailed(argv, proc.returncode, out)
        return proc.returncode, out, wall, rss

    def backends(self):
        """`dropref backends --json`: the registry as a dict."""
        return json.loads(self.run(["backends", "--json"])[1])

    def render_argv(self, args):
        """`dropref render ARGS --stats STATS.json`: the statistics file next
        to the EXR that -o names."""
        args = [str(a) for a in args]
        out = args[args.index("-o") + 1]
        stats = os.path.splitext(out)[0] + ".stats.json"
        return args + ["--stats", stats], stats

    def render(self, scene, out_exr, args=(), preview=None):
        """One render: its statistics (parse_stats) plus wall and RSS."""
        argv = ["render"]
        argv += ["--demo"] if scene == "--demo" else [scene]
        argv += ["-o", out_exr] + list(args)
        if preview:
            argv += ["--preview", preview]
        argv, stats_path = self.render_argv(argv)
        _, out, wall, rss = self.run(argv)
        summary = read_stats(stats_path)
        summary["wall"] = wall
        summary["process_rss_mib"] = rss
        summary["argv"] = argv
        return summary

    def compare(self, test_exr, reference_exr, json_path, heatmap=None, fail=None):
        """`dropref compare` (exit 1 only says a threshold broke): the
        dropref-compare/1 report as a dict."""
        argv = ["compare", test_exr, reference_exr, "--json", json_path, "--no-ztest"]
        if heatmap:
            argv += ["--heatmap", heatmap]
        if fail is not None:
            argv += ["--fail", repr(float(fail))]
        self.run(argv, accept=(0, 1))
        with open(json_path) as f:
            return json.load(f)


# ---- what the commands write ---------------------------------------------------

def read_stats(path):
    """The figures of a `render --stats` file (docs/stats.md) under the names
    the tables use; a figure a backend does not have is absent."""
    with open(path) as f:
        j = json.load(f)
    r, c, g = j.get("render", {}), j.get("command", {}), j.get("gl", {})
    s = {}

    def put(key, group, name, scale=1.0):
        v = group.get(name)
        if isinstance(v, (int, float)):
            s[key] = v * scale
    put("scene_s", c, "scene_seconds")
    put("render_s", c, "render_seconds")
    put("write_s", c, "write_seconds")
    put("command_s", c, "seconds")
    put("rss_mib", c, "peak_rss_bytes", 1.0 / (1 << 20))
    put("pixels_s", r, "pixel_seconds")
    put("bvh_s", r, "build_seconds")
    put("embree_peak_mib", r, "embree_peak_bytes", 1.0 / (1 << 20))
    put("droplets", r, "droplets")
    if isinstance(r.get("rays"), (int, float)) and r.get("seconds"):
        s["rays_per_s"] = r["rays"] / r["seconds"]
    if "renderer" in g:
        s["gl_renderer"] = f"{g['renderer']}, {g.get('version', '')}"
    for name in ("setup", "opaque", "cull", "cascade", "draw_total", "readback", "composite",
                 "total", "frame"):
        put("gl_" + ("draw" if name == "draw_total" else name) + "_ms", g, name + "_ms")
    if "gl_frame_ms" in s:
        s["frame_s"] = s.pop("gl_frame_ms") / 1000.0
    put("gl_kept", g, "kept_after_cull")
    put("gl_peels", g, "layers")
    put("gl_level_min", g, "level_min")
    put("gl_level_max", g, "level_max")
    put("gl_level_cap", g, "level_cap")
    put("gl_bound_broken", g, "bound_broken")
    # the CPU backends' frame is their pixel loop; a GL render's pixels are
    # its frame
    if "pixels_s" not in s and "frame_s" in s:
        s["pixels_s"] = s["frame_s"]
    if "frame_s" not in s and "pixels_s" in s:
        s["frame_s"] = s["pixels_s"]
    s["stats"] = j
    return s


# ---- repeated runs ------------------------------------------------------------

class Timing:
    """The median, min and max of one figure over the repeated runs."""

    def __init__(self, values):
        values = [v for v in values if v is not None]
        self.values = values
        self.median = statistics.median(values) if values else float("nan")
        self.min = min(values) if values else float("nan")
        self.max = max(values) if values else float("nan")

    def text(self, scale=1.0, digits=3):
        if not self.values:
            return "–"
        fmt = f"{{:.{digits}g}}"
        return (fmt.format(self.median * scale) + " [" + fmt.format(self.min * scale) + "–" +
                fmt.format(self.max * scale) + "]")


def repeated(dropref, jobs, repeats, label="", loads=None):
    """Runs every job `repeats` times, interleaved. A job is a dict with
    key, scene, out, args (and optional preview, written on the last round
    only). Each run is one timing: `loads` (a progress.LoadLog) records the
    load around it, the summary keeps it as load_before / load_after.
    Returns {key: [summary per round]}; the EXR of the last round is left
    at job['out']."""
    results = {job["key"]: [] for job in jobs}
    total, done = repeats * len(jobs), 0
    for r in range(repeats):
        for i, job in enumerate(jobs):
            done += 1
            dropref.progress(f"{label} round {r + 1}/{repeats}: {job['key']} "
                             f"(run {done} of {total})")
            preview = job.get("preview") if r == repeats - 1 else None

            def run():
                return dropref.render(job["scene"], job["out"], job.get("args", ()), preview)
            summary = loads.around(f"{label}: {job['key']}", run) if loads else run()
            if loads:
                summary["load_before"], summary["load_after"] = loads.samples[-1][2:]
            results[job["key"]].append(summary)
    return results


def timing(runs, field):
    return Timing([run.get(field) for run in runs])

