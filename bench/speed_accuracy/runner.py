"""Running `dropref`: renders timed in repeated, interleaved rounds,
comparisons, and the numbers the commands print.

Every timing is the median of `repeats` runs with its min and max. The
runs of the variants of one table are interleaved (round 1 of every
variant, then round 2, ...), so a slow minute on a shared machine spreads
over all of them instead of landing on one: the ratios of a table are
measured in the same run.
"""
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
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

    def help_text(self, command="render"):
        return self.run([command, "--help"])[1]

    def render(self, scene, out_exr, args=(), preview=None):
        """One render: the parsed summary (parse_render) plus wall and RSS."""
        argv = ["render"]
        argv += ["--demo"] if scene == "--demo" else [scene]
        argv += ["-o", out_exr] + list(args)
        if preview:
            argv += ["--preview", preview]
        _, out, wall, rss = self.run(argv)
        summary = parse_render(out)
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


# ---- what the commands print --------------------------------------------------

_NUMBER = r"([-+0-9.eE]+|nan|inf)"


def _num(pattern, text, default=None):
    m = re.search(pattern, text)
    return float(m.group(1)) if m else default


def parse_render(text):
    """The figures of `dropref render`'s summary (both backends); a figure
    a backend does not print is absent."""
    s = {}
    m = re.search(r"seconds: scene " + _NUMBER + r", render call " + _NUMBER +
                  r" \(pixels " + _NUMBER + r"\), write " + _NUMBER + r", command " +
                  _NUMBER, text)
    if m:
        s.update(scene_s=float(m.group(1)), render_s=float(m.group(2)),
                 pixels_s=float(m.group(3)), write_s=float(m.group(4)),
                 command_s=float(m.group(5)))
    v = _num(r"BVH build " + _NUMBER + " s", text)
    if v is not None:
        s["bvh_s"] = v
    v = _num(r"Embree peak memory " + _NUMBER + " MiB", text)
    if v is not None:
        s["embree_peak_mib"] = v
    v = _num(r"droplets (\d+), triangles", text)
    if v is not None:
        s["droplets"] = v
    v = _num(r", peak memory " + _NUMBER + " MiB", text)
    if v is not None:
        s["rss_mib"] = v
    v = _num(r", " + _NUMBER + r" rays/s", text)
    if v is not None:
        s["rays_per_s"] = v
    m = re.search(r"GL: (.*)", text)
    if m:
        s["gl_renderer"] = m.group(1).strip()
    m = re.search(r"ms: setup " + _NUMBER + r", opaque " + _NUMBER + r", cull " + _NUMBER +
                  r", cascade " + _NUMBER + r", draw " + _NUMBER + r" \(([^)]*)\), readback " +
                  _NUMBER + r", composite " + _NUMBER + r", total " + _NUMBER, text)
    if m:
        s.update(gl_setup_ms=float(m.group(1)), gl_opaque_ms=float(m.group(2)),
                 gl_cull_ms=float(m.group(3)), gl_cascade_ms=float(m.group(4)),
                 gl_draw_ms=float(m.group(5)), gl_readback_ms=float(m.group(7)),
                 gl_composite_ms=float(m.group(8)), gl_total_ms=float(m.group(9)))
        # the frame: every pass after the context, programs and uploads
        s["frame_s"] = (s["gl_total_ms"] - s["gl_setup_ms"]) / 1000.0
    m = re.search(r"kept after culling (\d+)", text)
    if m:
        s["gl_kept"] = int(m.group(1))
    m = re.search(r"peels drawn (\d+) of (\d+)", text)
    if m:
        s["gl_peels"] = int(m.group(1))
    m = re.search(r"tessellation levels (\d+)\.\.(\d+) \(cap (\d+)\), bound broken at the cap "
                  r"for (\d+) droplets", text)
    if m:
        s.update(gl_level_min=int(m.group(1)), gl_level_max=int(m.group(2)),
                 gl_level_cap=int(m.group(3)), gl_bound_broken=int(m.group(4)))
    # the model's "render X s" is its pixel loop (a build without the
    # `seconds:` line says only that)
    v = _num(r"\n  render " + _NUMBER + r" s, ", text)
    if v is not None and "pixels_s" not in s:
        s["pixels_s"] = v
    if "frame_s" not in s and "pixels_s" in s:
        s["frame_s"] = s["pixels_s"]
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


def repeated(dropref, jobs, repeats, label=""):
    """Runs every job `repeats` times, interleaved. A job is a dict with
    key, scene, out, args (and optional preview, written on the last round
    only). Returns {key: [summary per round]}; the EXR of the last round is
    left at job['out']."""
    results = {job["key"]: [] for job in jobs}
    for r in range(repeats):
        for i, job in enumerate(jobs):
            dropref.progress(f"{label} round {r + 1}/{repeats}: {job['key']}")
            preview = job.get("preview") if r == repeats - 1 else None
            results[job["key"]].append(
                dropref.render(job["scene"], job["out"], job.get("args", ()), preview))
    return results


def timing(runs, field):
    return Timing([run.get(field) for run in runs])


def progress_printer(enabled):
    """One line, rewritten in place, on a terminal; nothing otherwise."""
    if not enabled:
        return lambda text: None
    width = [0]

    def show(text):
        line = text[:110]
        sys.stderr.write("\r" + line + " " * max(0, width[0] - len(line)))
        sys.stderr.flush()
        width[0] = len(line)
    return show
