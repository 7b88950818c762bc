"""What every section of the report shares: the profile (how big and how
many), the folders, the dropref runner, and helpers to render, time and
compare.
"""
import os
import shutil

from . import scenes
from .runner import Dropref, repeated, timing


class Profile:
    """How much a run measures. `full` is the report; `quick` is the same
    report smaller (CI runs it, a few minutes on 2 cores); `tiny` is the
    smallest run that still fills every section (the page test)."""

    def __init__(self, name):
        self.name = name
        full, quick = name == "full", name == "quick"
        # tiny checks the report's code, not the machine: one run per timing
        self.repeats = 3 if full or quick else 1
        # the knob scene (oracle and method knobs, backends)
        self.knobs_size = (320, 240) if full else (160, 120) if quick else (64, 48)
        self.knobs_droplets = 60 if full or quick else 12
        self.spp_list = ([1, 2, 4, 8, 16, 32, 64, 128, 256] if full else
                         [1, 2, 4, 8, 16, 32, 64] if quick else [1, 4])
        self.spp_reference = 1024 if full else 256 if quick else 16
        self.layers_list = ([1, 2, 3, 4, 5, 6, 8] if full else [1, 2, 3, 4, 6, 8] if quick
                            else [1, 2])
        self.layers_reference = 16 if full or quick else 4
        self.lod_size = (640, 480) if full else (240, 180) if quick else (96, 72)
        self.lod_dp = ([0.125, 0.25, 0.5, 1, 2, 4, 8] if full else
                       [0.125, 0.5, 2, 8] if quick else [0.5, 4])
        self.lod_spp = 16 if full or quick else 4
        self.newton_list = [1, 2, 3, 4, 5, 6] if full else [1, 2, 3, 4] if quick else [1, 3]
        self.gl_layers_list = [1, 2, 3, 4, 6, 8] if full else [1, 2, 4, 8] if quick else [1, 2]
        # scale: the demo scene with N droplets
        self.scale_size = (640, 360) if full else (320, 180) if quick else (96, 54)
        self.scale_model = ([10**3, 10**4, 10**5, 10**6, 10**7] if full else
                            [10**3, 10**4, 10**5, 10**6] if quick else [10**3, 10**4])
        self.scale_gl = ([10**3, 10**4, 10**5, 10**6] if full else
                         [10**3, 10**4, 10**5] if quick else [10**3])
        self.trace_args = ([] if full else ["--quick"] if quick else
                           ["--max-n", "10000", "--rays", "5000"])
        self.backend_spp = 16 if full else 4 if quick else 1
        self.physics_spp = 1024 if full else 256 if quick else 16
        # the fixed costs: one droplet, 640x480
        self.fixed_size = (640, 480) if full or quick else (64, 48)
        self.fixed_repeats = 5 if full else 3 if quick else 1


class Context:
    def __init__(self, source_root, build_dir, out_dir, profile, progress, loads):
        self.source_root = source_root
        self.build_dir = build_dir
        self.out = out_dir
        self.profile = profile
        self.images = os.path.join(out_dir, "images")
        self.plots = os.path.join(out_dir, "plots")
        self.scene_dir = os.path.join(out_dir, "scenes")
        self.work = os.path.join(out_dir, "work")  # EXRs and JSON, removed at the end
        for d in (self.images, self.plots, self.scene_dir, self.work):
            os.makedirs(d, exist_ok=True)
        self.dropref = Dropref(os.path.join(build_dir, "src", "cli", "dropref"), self.work,
                               progress)
        self.progress = progress
        self.loads = loads  # progress.LoadLog: the load around every timing
        self._help = None
        self._cache = {}

    # ---- files -------------------------------------------------------------

    def scene(self, name, scene):
        return scenes.write_scene(scene, os.path.join(self.scene_dir, name + ".json"))

    def exr(self, name):
        return os.path.join(self.work, name + ".exr")

    def image(self, name):
        return os.path.join(self.images, name + ".png")

    def plot_path(self, name):
        return os.path.join(self.plots, name + ".png")

    def rel(self, path):
        return os.path.relpath(path, self.out)

    def cleanup(self):
        shutil.rmtree(self.work, ignore_errors=True)

    def bench(self, folder, name):
        return os.path.join(self.build_dir, "bench", folder, name)

    # ---- what this tree's dropref offers -------------------------------------------

    def registry(self):
        """`dropref backends --json`, read once."""
        if self._help is None:
            self._help = self.dropref.backends()["backends"]
        return self._help

    def backend_names(self):
        return [b["name"] for b in self.registry()]

    def option_values(self, option):
        """What this tree's `dropref render` takes for an option, from the
        registry: "--backend" -> the backends' names; a backend option's flag
        ("--geometry") -> its choices (any backend that has it); [] when no
        backend has such an option."""
        if option == "--backend":
            return self.backend_names()
        for b in self.registry():
            for o in b["options"]:
                if o["flag"] == option:
                    return o.get("choices", [])
        return []

    # ---- rendering -----------------------------------------------------------

    def timed(self, jobs, label):
        """Runs each job profile.repeats times, interleaved (runner.repeated)."""
        return repeated(self.dropref, jobs, self.profile.repeats, label, self.loads)

    def render_once(self, scene_path, name, args=(), preview=True):
        self.progress(f"render {name}")
        return self.dropref.render(scene_path, self.exr(name), args,
                                   self.image(name) if preview else None)

    def compare(self, test_name, reference_name, name, heatmap=False, fail=None):
        """Compares work/TEST.exr with work/REFERENCE.exr."""
        self.progress(f"compare {name}")
        return self.dropref.compare(self.exr(test_name), self.exr(reference_name),
                                    os.path.join(self.work, name + ".json"),
                                    self.image(name + "-heatmap") if heatmap else None,
                                    fail=fail)

    def cached(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]


def stat(report, layer="beauty", mask="all", metric="rmse"):
    """One metric of a dropref-compare/1 report (NaN when absent)."""
    try:
        v = report["layers"][layer][mask][metric]
    except KeyError:
        return float("nan")
    return float("nan") if v is None else float(v)


__all__ = ["Profile", "Context", "stat", "timing"]
