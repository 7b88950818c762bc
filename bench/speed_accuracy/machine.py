"""The machine a report was measured on: CPU model, cores, memory, the GL
renderer, Embree, the OS, the build, the source revision and how busy the
machine was (the load average before and after: timings on a shared
machine are noisy, which is why every time is a median with its range).
"""
import json
import os
import platform
import re
import subprocess

from .document import Section, Table


def _read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


def cpu_model():
    m = re.search(r"^model name\s*:\s*(.*)$", _read("/proc/cpuinfo"), re.M)
    return m.group(1).strip() if m else platform.processor() or "unknown"


def memory_gib():
    m = re.search(r"^MemTotal:\s*(\d+) kB", _read("/proc/meminfo"), re.M)
    return int(m.group(1)) / 2**20 if m else float("nan")


def os_name():
    m = re.search(r'^PRETTY_NAME="?([^"\n]*)"?', _read("/etc/os-release"), re.M)
    return (m.group(1) if m else platform.system()) + ", kernel " + platform.release()


def build_type(build_dir):
    try:
        with open(os.path.join(build_dir, "meson-info", "intro-buildoptions.json")) as f:
            opts = {o["name"]: o["value"] for o in json.load(f)}
        return f"{opts.get('buildtype', '?')} (meson, {os.path.basename(build_dir)})"
    except (OSError, ValueError, KeyError):
        return "unknown"


def revision(source_root):
    try:
        rev = subprocess.run(["git", "-C", source_root, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", source_root, "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               check=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"


def gl_renderer(ctx):
    """The GL renderer string of a one-droplet GL render, or why there is
    none."""
    from .runner import CommandFailed
    if "gl" not in ctx.option_values("--backend"):
        return "no GL backend in this tree"
    try:
        s = ctx.dropref.render("--demo", ctx.exr("gl-renderer"),
                               ["--backend", "gl", "--droplets", "1", "--width", "16",
                                "--height", "16", "--spp", "1"])
        return s.get("gl_renderer", "not printed")
    except CommandFailed as e:
        return "no GL context: " + str(e).split(": ")[-1]


def machine_section(ctx, started, load_before, load_after, duration_s, trace_header, loads):
    cores = os.cpu_count()
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else cores
    sec = Section("machine", "Machine")
    t = sec.table(Table("machine", ["what", "value"]))
    t.add("CPU", cpu_model())
    t.add("cores", f"{cores} online, {usable} usable by this process")
    t.add("memory", f"{memory_gib():.1f} GiB")
    t.add("GL renderer", gl_renderer(ctx))
    t.add("Embree", trace_header.split(";")[0] if trace_header else "unknown")
    t.add("OS", os_name())
    t.add("Python", platform.python_version())
    t.add("build", build_type(ctx.build_dir))
    t.add("source", revision(ctx.source_root))
    t.add("profile", f"{ctx.profile.name} ({ctx.profile.repeats} runs per timing)")
    t.add("started", started)
    t.add("load average before (1, 5, 15 min)", ", ".join(f"{x:.2f}" for x in load_before))
    t.add("load average after", ", ".join(f"{x:.2f}" for x in load_after))
    n, over, peak = loads.loaded()
    t.add("timings under load", f"{over} of {n} timings ran with the 1-minute load above the "
          f"{loads.cores} cores (sampled before and after each; the highest: {peak:.2f})"
          if n else "no timing ran")
    t.add("duration", f"{duration_s / 60:.1f} min ({ctx.dropref.commands} dropref commands)")
    return sec
