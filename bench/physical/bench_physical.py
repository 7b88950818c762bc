"""bench_physical.py — driven by bench/physical/run (see there).

Writes REPORT.md, results.json and heatmaps/ into the output folder:

1. model vs physics: for the demo and every golden scene, the model and the
   physical backend (the scene's own settings; the physical at a target
   noise), dropref compare on beauty and on groups of layers where the two
   describe the same light (reflection; light through the droplet;
   everything behind and around the droplets), heatmaps of beauty, and the
   physical-only effects (polarisation, shadows, caustics) as their share
   of the image;
2. speed: the peers-like scene (640 x 480, n = 1.33, absorption, sun + sky)
   with 1, 10^3, 10^4, 10^5 droplets at 16 spp, without camera connections
   (pixel sampling alone finds the glints) and with them: relative noise,
   rays/s, time to a relative noise, peak memory, camera connections per
   second; and, with them, each layer's share of the image and of its noise
   (two seeds), so what is left to chance (light through two or more
   droplets, refracted onto the ground from beyond the connection reach)
   shows;
3. a single-droplet caustic under the real sun at equal time with and without
   exact sun connections: the noise ratio (two seeds each);
4. optionally Cycles on the 10^5 scene at 64 spp (two 32-spp seeds): its
   noise, its time, and the time the physical backend needs for that noise.

Relative noise everywhere: the RMS over pixels and R, G, B of the standard
error of the pixel mean, over the mean pixel value (docs/model.md §13). From
two renders with different seeds: RMS(a - b) / sqrt(2) per render, over the
mean.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenes  # noqa: E402


def run(cmd, log=None, ok_codes=(0,)):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.time() - t0
    if log:
        with open(log, "a") as f:
            f.write("$ " + " ".join(cmd) + "\n" + p.stdout + "\n")
    if p.returncode not in ok_codes:
        sys.exit("bench: command failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-3000:]))
    return p.stdout, dt


def loadavg():
    """The 1-minute load average: the machine may be shared, and a timing
    taken under load is slower by about load / cores."""
    try:
        return float(open("/proc/loadavg").read().split()[0])
    except (OSError, ValueError, IndexError):
        return -1.0


def summary(stats_path):
    """The figures of a `dropref render --stats` file (docs/stats.md)."""
    with open(stats_path) as f:
        j = json.load(f)
    r, c, ph = j.get("render", {}), j.get("command", {}), j.get("physical", {})
    out = {}
    if "seconds" in r:
        out["seconds"] = r["seconds"]
        if r.get("rays") is not None and r["seconds"]:
            out["rays_per_s"] = r["rays"] / r["seconds"]
    if "peak_rss_bytes" in c:
        out["peak_mib"] = c["peak_rss_bytes"] / (1 << 20)
    if "build_seconds" in r:
        out["build_s"] = r["build_seconds"]
    if "paths" in ph:
        out["spp"], out["rounds"] = int(r["spp"]), int(r["rounds"])
        noise = r.get("relative_noise")
        out["noise"] = float("inf") if noise is None else float(noise)
        out["connections"] = int(ph.get("connections", 0))
        out["connection_paths"] = int(ph.get("connection_paths", 0))
        out["camera_connections"] = int(ph.get("camera_connections", 0))
        out["camera_paths"] = int(ph.get("camera_paths", 0))
        out["splat_s"] = r.get("splat_seconds")
    return out


class Bench:
    def __init__(self, a):
        self.a = a
        self.out = a.out
        self.work = os.path.join(self.out, "work")
        os.makedirs(self.work, exist_ok=True)
        os.makedirs(os.path.join(self.out, "heatmaps"), exist_ok=True)
        self.log = os.path.join(self.out, "commands.log")
        # A run of some sections (--only) adds to the log of the others.
        open(self.log, "a" if a.only else "w").close()
        self.results = {"quick": a.quick}
        self.report = []

    def dropref(self, *args):
        return run([self.a.dropref] + [str(x) for x in args], self.log)

    def render(self, scene, out, *args):
        load0 = loadavg()
        stats = os.path.splitext(out)[0] + ".stats.json"
        text, wall = self.dropref("render", scene, "-o", out, "--threads", 2, "--stats", stats,
                                  *args)
        s = summary(stats)
        s["wall"] = wall
        s["load"] = max(load0, loadavg())
        return s

    def compare(self, a, b, heatmap=None):
        js = a + ".cmp.json"
        args = ["compare", a, b, "--json", js]
        if heatmap:
            args += ["--heatmap", heatmap]
        # Exit 1 is a verdict (thresholds, z-test), not an error, here.
        text, _ = run([self.a.dropref] + args + ["--fail", "1e30", "--warn", "1e30"], self.log, ok_codes=(0, 1))
        with open(js) as f:
            return json.load(f)

    def mean(self, exr, channels="R,G,B"):
        tmp = exr + ".sel.exr"
        run(["oiiotool", exr, "--ch", channels, "-o", tmp], self.log)
        text, _ = run(["iinfo", "-v", "--stats", tmp], self.log)
        m = re.search(r"Stats Avg: ([0-9.e+\- ]+)", text)
        vals = [float(v) for v in m.group(1).split()]
        os.remove(tmp)
        return sum(vals) / len(vals)

    def group(self, exr, layers, out):
        """An EXR whose R, G, B are the sum of the given layers of exr."""
        cmd = ["oiiotool"]
        for i, layer in enumerate(layers):
            cmd += [exr, "--ch", "R=%s.R,G=%s.G,B=%s.B" % (layer, layer, layer)]
            if i:
                cmd += ["--add"]
        cmd += ["-o", out]
        run(cmd, self.log)

    def two_seed_noise(self, a, b, robust=False):
        """Relative noise of one render from two seeds: RMS(a − b)/√2 over
        the mean; robust: mean |a − b| · √(π/2)/√2 instead (the same for
        Gaussian noise, far less moved by a few fireflies)."""
        c = self.compare(a, b)
        d = beauty_stat(c, "all", "mean_abs") * math.sqrt(math.pi / 2.0) if robust else beauty_stat(c, "all", "rmse")
        return d / math.sqrt(2.0) / max(1e-30, 0.5 * (self.mean(a) + self.mean(b)))


def beauty_stat(c, mask, key):
    masks = c["layers"]["beauty"]
    return masks[mask][key] if mask in masks else None


MODEL_GROUPS = {
    "reflection": (["env_reflection", "front_specular"], ["reflected"]),
    "through the droplet": (["env_refraction", "back_diffuse", "back_specular", "front_diffuse"],
                            ["transmitted", "internal_1", "internal_2plus", "multi_droplet"]),
    "behind and around": (["background"], ["environment", "opaque_direct", "opaque_indirect"]),
}


def model_vs_physics(b):
    a = b.a
    cases = []
    demo_json = os.path.join(b.work, "demo.json")
    w, h, n = (320, 180, 20000) if a.quick else (480, 270, 200000)
    # The demo as a file (its JSON), at the bench's size, with the sky's sun
    # set to the light so both backends show one sun.
    demo = {
        "format": "dropref-scene/1",
        "camera": {"type": "perspective", "position": [1.55, 0.62, 1.45], "look_at": [0.0, 0.2, 0.62],
                   "fov_y_degrees": 38, "near": 0.05, "far": 200, "width": w, "height": h},
        "liquid": {"n": 1.333, "absorption": [0.45, 0.065, 0.02], "diffuse": [0.02, 0.025, 0.03],
                   "roughness": 0.08, "specular_weight": 1.0},
        "light": {"direction": [-0.45, -0.8, -0.4], "intensity": [3.0, 2.9, 2.7]},
        "environment": {"type": "sky", "zenith": [0.2, 0.38, 0.85], "horizon": [0.75, 0.82, 0.92],
                        "ground": [0.12, 0.11, 0.1]},
        "objects": [
            {"type": "ground", "height": 0, "extent": 60, "albedo": [0.06, 0.06, 0.065]},
            {"type": "tyre", "center": [0, 0.33, 0], "axis": [1, 0, 0], "major_radius": 0.21,
             "minor_radius": 0.12, "segments": [128, 40], "albedo": [0.03, 0.03, 0.03]},
            {"type": "box", "min": [-1.1, 0, -4], "max": [-0.9, 0.15, 4], "albedo": [0.45, 0.44, 0.42]}],
        "droplets": {"generator": "splash", "seed": 1, "count": n, "source": [0, 0.03, 0.12],
                     "source_extent": [0.07, 0.01, 0.03], "direction": [0, 0.55, 1], "spread_degrees": 28,
                     "speed": 3.2, "speed_jitter": 0.35,
                     "radius": {"median": 0.0012, "sigma": 0.45, "min": 0.0002, "max": 0.005},
                     "time_min": 0.02, "time_max": 0.3, "floor": 0},
        "render": {"spp": 4, "seed": 0, "layers": 4},
    }
    with open(demo_json, "w") as f:
        json.dump(demo, f, indent=1)
    cases.append(("demo", demo_json))
    golden = os.path.join(a.root, "golden", "scenes")
    for name in sorted(os.listdir(golden)):
        if name.endswith(".json"):
            cases.append((name[:-5], os.path.join(golden, name)))
    # Fixed spp: a target noise would chase the sun's glints, which pixel
    # sampling finds by chance (docs/model.md §13) and which dominate the
    # noise measure of a scene with droplets under the real sun.
    rows = []
    for name, scene in cases:
        spp = 32 if a.quick else (32 if name == "demo" else 128)
        m_exr = os.path.join(b.work, name + "_model.exr")
        p_exr = os.path.join(b.work, name + "_physical.exr")
        sp_exr = os.path.join(b.work, name + "_physical_sp.exr")
        b.render(scene, m_exr, "--spp", 16)
        ps = b.render(scene, p_exr, "--backend", "physical", "--spp", spp)
        b.render(scene, sp_exr, "--backend", "physical", "--spp", spp, "--polarization", "sp", "--seed", 7)
        floor_exr = os.path.join(b.work, name + "_physical_seed2.exr")
        b.render(scene, floor_exr, "--backend", "physical", "--spp", spp, "--seed", 9)
        heat = os.path.join(b.out, "heatmaps", name + "_beauty.png")
        c = b.compare(p_exr, m_exr, heatmap=heat)
        mean_p = b.mean(p_exr)
        row = {"scene": name, "physical_spp": ps.get("spp"), "physical_noise": ps.get("noise"),
               "mean_physical": mean_p, "mean_model": b.mean(m_exr),
               "beauty": {mask: {k: beauty_stat(c, mask, k) for k in ("mean_abs", "rmse", "max_abs")}
                          for mask in ("all", "interior", "background", "silhouette")
                          if beauty_stat(c, mask, "mean_abs") is not None},
               "heatmap": os.path.relpath(heat, b.out)}
        groups = {}
        for gname, (mlayers, players) in MODEL_GROUPS.items():
            gm, gp = os.path.join(b.work, "g_m.exr"), os.path.join(b.work, "g_p.exr")
            b.group(m_exr, mlayers, gm)
            b.group(p_exr, players, gp)
            gc = b.compare(gp, gm)
            groups[gname] = {"model_mean": b.mean(gm), "physical_mean": b.mean(gp),
                             "mean_abs": beauty_stat(gc, "all", "mean_abs"),
                             "rmse": beauty_stat(gc, "all", "rmse")}
        row["groups"] = groups
        # Physics' own terms the method lacks, as shares of the mean pixel.
        shares = {}
        for layer in ("opaque_indirect", "multi_droplet", "internal_1", "internal_2plus"):
            shares[layer] = b.mean(p_exr, "%s.R,%s.G,%s.B" % (layer, layer, layer)) / max(mean_p, 1e-30)
        row["physical_shares"] = shares
        cp = b.compare(sp_exr, p_exr)
        row["polarisation"] = {"mean_abs": beauty_stat(cp, "all", "mean_abs"),
                               "interior_mean_abs": beauty_stat(cp, "interior", "mean_abs"),
                               "rmse": beauty_stat(cp, "all", "rmse")}
        # The noise floor: two unpolarised renders with other seeds.
        cf = b.compare(floor_exr, p_exr)
        row["noise_floor"] = {"mean_abs": beauty_stat(cf, "all", "mean_abs"),
                              "interior_mean_abs": beauty_stat(cf, "interior", "mean_abs")}
        rows.append(row)
    b.results["model_vs_physics"] = rows


CLASS_LAYERS = ["environment", "reflected", "transmitted", "internal_1", "internal_2plus", "multi_droplet",
                "opaque_direct", "opaque_indirect"]
# The classes whose sunlight the camera connections carry (orders -1 .. K-1,
# K = connection_orders, default 2) and those left to pixel sampling.
CONNECTED = ["reflected", "transmitted", "internal_1"]
LEFT_TO_CHANCE = ["internal_2plus", "multi_droplet", "opaque_indirect"]


def speed(b):
    a = b.a
    counts = [1, 1000] if a.quick else [1, 1000, 10000, 100000]
    w, h = (320, 240) if a.quick else (640, 480)
    spp = 8 if a.quick else 16
    rows, layers = [], []
    for n in counts:
        scene = os.path.join(b.work, "peers_%d.json" % n)
        scenes.write_peers(scene, n, w, h)
        for camera in ("off", "on"):
            extra = ["--no-camera-connections"] if camera == "off" else []
            exr = [os.path.join(b.work, "peers_%d_%s_%d.exr" % (n, camera, seed)) for seed in (1, 2)]
            s = b.render(scene, exr[0], "--backend", "physical", "--spp", spp, "--seed", 1, *extra)
            b.render(scene, exr[1], "--backend", "physical", "--spp", spp, "--seed", 2, *extra)
            s.update({"droplets": n, "width": w, "height": h, "camera_connections_on": camera == "on",
                      "extrapolated_s_to_1pct": s["seconds"] * (s["noise"] / 0.01) ** 2 if s.get("noise") else None})
            if s.get("splat_s"):
                s["camera_connections_per_cpu_s"] = s["camera_connections"] / s["splat_s"]
            # Where the image and its noise are, layer by layer: two seeds
            # (RMS of the difference / sqrt 2, over the image's mean).
            c = b.compare(exr[0], exr[1])
            mean = b.mean(exr[0])
            norm = math.sqrt(2.0) * max(mean, 1e-30)
            s["two_seed_noise"] = c["layers"]["beauty"]["all"]["rmse"] / norm
            for gname, group in (("connected", CONNECTED), ("left_to_chance", LEFT_TO_CHANCE)):
                g = [os.path.join(b.work, "g%d.exr" % k) for k in (1, 2)]
                for k in (0, 1):
                    b.group(exr[k], group, g[k])
                gc = b.compare(g[0], g[1])
                s[gname + "_noise"] = beauty_stat(gc, "all", "rmse") / norm
                s[gname + "_share"] = b.mean(g[0]) / max(mean, 1e-30)
            row = {"droplets": n, "camera": camera, "mean": mean}
            for layer in CLASS_LAYERS:
                st = c["layers"].get(layer, {}).get("all", {})
                row[layer] = {"share": b.mean(exr[0], "%s.R,%s.G,%s.B" % (layer, layer, layer)) / max(mean, 1e-30),
                              "noise": (st.get("rmse") or 0.0) / norm}
            rows.append(s)
            layers.append(row)
    b.results["speed"] = rows
    b.results["speed_layers"] = layers


def caustic(b):
    a = b.a
    scene = os.path.join(b.work, "caustic.json")
    w, h = (160, 120) if a.quick else (320, 240)
    scenes.write_caustic(scene, w, h)
    spp_c = 16 if a.quick else 64
    res = {}
    for label, extra in (("connections", []), ("plain", ["--no-connections"])):
        res[label] = []
    # Connections first; then plain path tracing at the spp that takes the same time.
    c1 = b.render(scene, os.path.join(b.work, "ca_c1.exr"), "--backend", "physical", "--spp", spp_c, "--seed", 1)
    c2 = b.render(scene, os.path.join(b.work, "ca_c2.exr"), "--backend", "physical", "--spp", spp_c, "--seed", 2)
    probe = b.render(scene, os.path.join(b.work, "ca_probe.exr"), "--backend", "physical", "--spp", spp_c,
                     "--no-connections", "--seed", 3)
    spp_p = max(1, int(round(spp_c * c1["seconds"] / max(probe["seconds"], 1e-9))))
    p1 = b.render(scene, os.path.join(b.work, "ca_p1.exr"), "--backend", "physical", "--spp", spp_p,
                  "--no-connections", "--seed", 1)
    p2 = b.render(scene, os.path.join(b.work, "ca_p2.exr"), "--backend", "physical", "--spp", spp_p,
                  "--no-connections", "--seed", 2)
    nc = b.two_seed_noise(os.path.join(b.work, "ca_c1.exr"), os.path.join(b.work, "ca_c2.exr"))
    npl = b.two_seed_noise(os.path.join(b.work, "ca_p1.exr"), os.path.join(b.work, "ca_p2.exr"))
    b.results["caustic"] = {"width": w, "height": h, "spp_connections": spp_c, "seconds_connections": c1["seconds"],
                            "spp_plain": spp_p, "seconds_plain": p1["seconds"], "noise_connections": nc,
                            "noise_plain": npl, "ratio": npl / nc if nc > 0 else None}


def cycles(b):
    a = b.a
    scene = os.path.join(b.work, "peers_cycles.json")
    scenes.write_peers(scene, 100000, 640, 480)
    csv = os.path.splitext(scene)[0] + ".csv"
    script = os.path.join(b.work, "cycles_scene.py")
    scenes.write_blender_script(script)
    out = os.path.join(b.work, "cycles_SEED.exr")
    if a.cycles_from:
        for seed in (1, 2):
            shutil.copy(os.path.join(a.cycles_from, "cycles_1e5_%d.exr" % seed), out.replace("SEED", str(seed)))
        log = open(os.path.join(a.cycles_from, "cycles_1e5.log")).read()
    else:
        log, _ = run(["blender", "-b", "-P", script, "--", csv, out, "32", "1,2", "640", "480"], b.log)
    secs = [float(v) for v in re.findall(r"CYCLES_RENDER_SECONDS seed \d+ ([0-9.]+)", log)]
    sampling = sampling_seconds(log)
    volume = None
    vol_log = os.path.join(a.cycles_from, "cycles_1e5_volume.log") if a.cycles_from else None
    if vol_log and os.path.exists(vol_log):
        vtext = open(vol_log).read()
        volume = {"render_call_s": [float(v) for v in re.findall(r"CYCLES_RENDER_SECONDS seed \d+ ([0-9.]+)", vtext)],
                  "sampling_s": sampling_seconds(vtext)}
    c1, c2 = out.replace("SEED", "1"), out.replace("SEED", "2")
    cmp = b.compare(c1, c2)
    rmse = beauty_stat(cmp, "all", "rmse")
    mean = 0.5 * (b.mean(c1) + b.mean(c2))
    noise64 = rmse / 2.0 / mean  # two 32-spp renders: σ64 = σ32/√2 = RMS(a − b)/2
    robust64 = beauty_stat(cmp, "all", "mean_abs") * math.sqrt(math.pi / 2.0) / 2.0 / mean
    ours = b.render(scene, os.path.join(b.work, "peers_cycles_ours.exr"), "--backend", "physical",
                    "--spp", 8, "--target-noise", noise64, "--max-spp", 4096, "--seed", 1)
    ours2 = b.render(scene, os.path.join(b.work, "peers_cycles_ours2.exr"), "--backend", "physical",
                     "--spp", ours["spp"], "--seed", 2)
    o1, o2 = os.path.join(b.work, "peers_cycles_ours.exr"), os.path.join(b.work, "peers_cycles_ours2.exr")
    n2 = b.two_seed_noise(o1, o2)
    r2 = b.two_seed_noise(o1, o2, robust=True)
    # And at Cycles' robust noise level: the spp our robust noise needs, by 1/√spp.
    spp_robust = max(1, int(math.ceil(ours["spp"] * (r2 / robust64) ** 2)))
    b.results["cycles"] = {"cycles_render_call_s": secs, "cycles_sampling_s": sampling,
                           "cycles_seconds_64spp": sum(sampling), "cycles_volume": volume,
                           "cycles_noise_64spp": noise64, "cycles_robust_noise_64spp": robust64, "cycles_mean": mean,
                           "ours_robust_noise_two_seed": r2, "ours_spp_for_cycles_robust_noise": spp_robust,
                           "ours_seconds_per_spp": ours["seconds"] / max(1, ours["spp"]),
                           "ours_spp": ours["spp"], "ours_seconds": ours["seconds"], "ours_build_s": ours.get("build_s"),
                           "ours_wall": ours["wall"], "ours_noise_variance": ours["noise"], "ours_noise_two_seed": n2,
                           "ours_mean": b.mean(os.path.join(b.work, "peers_cycles_ours.exr")),
                           "ours_load": max(ours["load"], ours2["load"])}
    c = b.results["cycles"]
    # Time to Cycles' 64-spp noise, noise ∝ 1/√t from what was measured
    # (the first round may already be below it).
    c["ours_seconds_to_cycles_rms"] = ours["seconds"] * (n2 / noise64) ** 2
    c["ours_seconds_to_cycles_robust"] = ours["seconds"] * (r2 / robust64) ** 2
    c["time_ratio_rms"] = c["ours_seconds_to_cycles_rms"] / max(1e-9, c["cycles_seconds_64spp"])
    c["time_ratio_robust"] = c["ours_seconds_to_cycles_robust"] / max(1e-9, c["cycles_seconds_64spp"])


def sampling_seconds(log):
    """Cycles' sampling time of each render in a Blender log: from its
    "Sample 0/N" line to its "Finished" line (the scene set-up before is
    left out)."""
    out, start = [], None
    for m in re.finditer(r"Time:(\d+):([0-9.]+) .*?\| (Sample 0/\d+|Finished)", log):
        t = 60 * int(m.group(1)) + float(m.group(2))
        if m.group(3).startswith("Sample"):
            start = t if start is None else start
        elif start is not None:
            out.append(t - start)
            start = None
    return out


def fmt(v, spec="%.3g"):
    return "—" if v is None else spec % v


def write_report(b):
    r = b.results
    L = ["# The physical bench%s" % (" (quick)" if r["quick"] else ""), "",
         "Regenerated by `bash bench/physical/run%s` (commands and outputs in "
         "`commands.log`). Relative noise: RMS standard error of the pixel means over their mean "
         "(docs/model.md §13). 2 threads; `load` is the machine's 1-minute load average during a timing "
         "(on a shared 2-core machine a load L slows a timing by about L/2)." % (" --quick" if r["quick"] else ""), ""]
    if "model_vs_physics" in r:
        L += ["## Model vs physics", "",
              "Beauty of the model against the physical backend (dropref compare; the model at 16 spp, "
              "the physical at the spp shown: differences well above the noise floor below are the "
              "method's). Masks as in dr_compare.h (an empty mask shows 0).", "",
              "| scene | physical spp (noise) | mean model / physical | beauty mean_abs all | interior | background | silhouette | max_abs |",
              "|---|---|---|---|---|---|---|---|"]
        for row in r["model_vs_physics"]:
            bt = row["beauty"]
            L.append("| %s | %s (%s) | %s / %s | %s | %s | %s | %s | %s |" % (
                row["scene"], row["physical_spp"], fmt(row["physical_noise"]), fmt(row["mean_model"]),
                fmt(row["mean_physical"]), fmt(bt["all"]["mean_abs"]),
                fmt(bt.get("interior", {}).get("mean_abs")), fmt(bt.get("background", {}).get("mean_abs")),
                fmt(bt.get("silhouette", {}).get("mean_abs")), fmt(bt["all"]["max_abs"])))
        L += ["", "Per group of layers (the model's terms against the physical classes that carry the same light):", "",
              "| scene | group | model mean | physical mean | mean_abs | rmse |", "|---|---|---|---|---|---|"]
        for row in r["model_vs_physics"]:
            for g, v in row["groups"].items():
                L.append("| %s | %s | %s | %s | %s | %s |" % (row["scene"], g, fmt(v["model_mean"]),
                                                              fmt(v["physical_mean"]), fmt(v["mean_abs"]), fmt(v["rmse"])))
        L += ["", "What physics has and the method lacks, as a share of the physical image's mean, and the "
              "polarisation (s/p carried through each droplet against the unpolarised mode):", "",
              "| scene | caustics, interreflection, light seen through droplets onto surfaces (opaque_indirect) | multi_droplet | internal_1 | internal_2plus | s/p vs unpolarised mean_abs (interior) | noise floor: two seeds, mean_abs (interior) |",
              "|---|---|---|---|---|---|---|"]
        for row in r["model_vs_physics"]:
            s = row["physical_shares"]
            L.append("| %s | %s | %s | %s | %s | %s (%s) | %s (%s) |" % (
                row["scene"], fmt(s["opaque_indirect"]), fmt(s["multi_droplet"]), fmt(s["internal_1"]),
                fmt(s["internal_2plus"]), fmt(row["polarisation"]["mean_abs"]),
                fmt(row["polarisation"]["interior_mean_abs"]), fmt(row["noise_floor"]["mean_abs"]),
                fmt(row["noise_floor"]["interior_mean_abs"])))
        L += ["", "Heatmaps (|model − physical| of beauty): " +
              ", ".join("[%s](%s)" % (row["scene"], row["heatmap"]) for row in r["model_vs_physics"]), ""]
    if "speed" in r:
        L += ["## Speed and noise (peers-like scene)", "",
              "At a fixed spp, without camera connections (`--no-camera-connections`: the glints left to pixel "
              "sampling, as before them) and with them (docs/model.md §13 \"Camera connections\"). Relative "
              "noise: from the variance layer (seed 1) and from two seeds; then the two-seed noise of the path "
              "classes the camera connections carry (%s) and of those left to pixel sampling (%s), each over the "
              "whole image's mean, with their share of it. Camera connections per second: per CPU second of the "
              "splat pass, summed over the threads (`render.splat_seconds`, thread CPU clocks: not slowed by the "
              "load)." % (" + ".join(CONNECTED), " + ".join(LEFT_TO_CHANCE)), "",
              "| droplets | size | camera connections | spp | relative noise (variance / two seeds) | connected classes: share, noise | left to chance: share, noise | render s | splat CPU s | camera connections (paths) | connections / CPU s | BVH s | rays/s | peak MiB | load |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for s in r["speed"]:
            on = s.get("camera_connections_on", True)
            L.append("| %d | %dx%d | %s | %s | %s / %s | %s, %s | %s, %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                s["droplets"], s["width"], s["height"], "on" if on else "off", s.get("spp"), fmt(s.get("noise")),
                fmt(s.get("two_seed_noise")), fmt(s.get("connected_share")), fmt(s.get("connected_noise")),
                fmt(s.get("left_to_chance_share")), fmt(s.get("left_to_chance_noise")),
                fmt(s.get("seconds")), fmt(s.get("splat_s")),
                "%d (%d)" % (s.get("camera_connections", 0), s.get("camera_paths", 0)) if on else "—",
                fmt(s.get("camera_connections_per_cpu_s")), fmt(s.get("build_s")), fmt(s.get("rays_per_s")),
                fmt(s.get("peak_mib"), "%.0f"), fmt(s.get("load"), "%.1f")))
        L.append("")
    if r.get("speed_layers"):
        L += ["Each path class's share of the image's mean and, in brackets, its two-seed noise over the image's "
              "mean. `multi_droplet` is light through two or more droplets (a glint seen through or in another "
              "droplet), `internal_2plus` the orders beyond the connected ones, `opaque_indirect` holds the light "
              "refracted onto the ground by droplets beyond the connection reach: all found by pixel sampling.", "",
              "| droplets | camera connections | " + " | ".join(CLASS_LAYERS) + " |",
              "|---|---|" + "---|" * len(CLASS_LAYERS)]
        for row in r["speed_layers"]:
            L.append("| %d | %s | %s |" % (row["droplets"], row.get("camera", "on"), " | ".join(
                "%s (%s)" % (fmt(row[k]["share"]), fmt(row[k]["noise"])) for k in CLASS_LAYERS)))
        L.append("")
    if "caustic" in r:
        c = r["caustic"]
        L += ["## A single-droplet caustic, equal time", "",
              "%dx%d, the real sun. With exact connections: %d spp in %.2f s; plain path tracing: %d spp in %.2f s. "
              "Relative noise (two seeds): %.3g with connections, %.3g without: **%.1f× less noise** at equal time "
              "(%.0f× fewer samples' worth)." % (c["width"], c["height"], c["spp_connections"], c["seconds_connections"],
                                                 c["spp_plain"], c["seconds_plain"], c["noise_connections"],
                                                 c["noise_plain"], c["ratio"] or 0, (c["ratio"] or 0) ** 2), ""]
    if "cycles" in r:
        c = r["cycles"]
        L += ["## Against Cycles (Blender 3.4, CPU, 2 threads)", "",
              "The 10^5-droplet peers-like scene, 640x480: clear glass icospheres (subdivision 3, smooth) of "
              "IOR 1.33, the sun lamp at 0.533°, the same sky gradient, no denoising, no clamping, caustics on, "
              "64 bounces. Cycles' noise from two 32-spp renders with other seeds (σ of their mean = RMS(a − b)/2). "
              "Render seconds: Cycles' sampling phase (its scene set-up, %s s per render, left out); dropref: the "
              "sampling loop (its BVH build shown apart)." % fmt(sum(c["cycles_render_call_s"]) / max(1, len(c["cycles_render_call_s"])) - c["cycles_seconds_64spp"] / 2, "%.0f"), "",
              "| | spp | render s | relative noise | mean |", "|---|---|---|---|---|",
              "| Cycles | 64 (2 × 32) | %s | %s | %s |" % (fmt(c["cycles_seconds_64spp"], "%.1f"),
                                                       fmt(c["cycles_noise_64spp"]), fmt(c["cycles_mean"])),
              "| dropref physical, target = Cycles' noise | %d | %s (+ BVH %s) | %s (variance) / %s (two seeds) | %s |" % (
                  c["ours_spp"], fmt(c["ours_seconds"], "%.1f"), fmt(c["ours_build_s"], "%.2f"),
                  fmt(c["ours_noise_variance"]), fmt(c["ours_noise_two_seed"]), fmt(c["ours_mean"])), "",
              "The RMS noise is dominated by fireflies (Cycles: the sun refracted onto the ground and glints "
              "found by chance). With the robust measure (mean |a − b|, scaled to σ): Cycles at 64 spp %s, "
              "dropref %s at %d spp, so dropref needs about %d spp (%s s at %s s per spp) for Cycles' level." % (
                  fmt(c["cycles_robust_noise_64spp"]), fmt(c["ours_robust_noise_two_seed"]), c["ours_spp"],
                  c["ours_spp_for_cycles_robust_noise"],
                  fmt(c["ours_spp_for_cycles_robust_noise"] * c["ours_seconds_per_spp"], "%.1f"),
                  fmt(c["ours_seconds_per_spp"], "%.2f")), ""]
        if c.get("time_ratio_rms") is not None:
            L += ["Time to Cycles' 64-spp noise (ours extrapolated from the render above by noise ∝ 1/√t, "
                  "two-seed noise): by RMS %s s, **%s of Cycles' time**; by the robust mean |a − b| %s s, "
                  "**%s of Cycles' time** (load average during dropref's renders %s)." % (
                      fmt(c["ours_seconds_to_cycles_rms"], "%.2f"), fmt(c["time_ratio_rms"]),
                      fmt(c["ours_seconds_to_cycles_robust"], "%.2f"), fmt(c["time_ratio_robust"]),
                      fmt(c.get("ours_load"), "%.1f")), ""]
        if c.get("cycles_volume"):
            v = c["cycles_volume"]
            L += ["With the droplets' absorption as a Volume Absorption shader (the scene exactly), one 32-spp "
                  "render: sampling %s s, the whole render call %s s (Cycles checks every object against every "
                  "volume object while it sets the scene up)." % (
                      ", ".join("%.1f" % x for x in v["sampling_s"]), ", ".join("%.0f" % x for x in v["render_call_s"])), ""]
    with open(os.path.join(b.out, "REPORT.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    with open(os.path.join(b.out, "results.json"), "w") as f:
        json.dump(r, f, indent=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dropref", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cycles", action="store_true")
    ap.add_argument("--cycles-from", help="a folder with cycles_1e5_{1,2}.exr and cycles_1e5.log already rendered")
    ap.add_argument("--only", help="comma-separated sections: model,speed,caustic,cycles")
    ap.add_argument("--out")
    a = ap.parse_args()
    if not a.out:
        a.out = os.path.join(a.root, "bench", "physical", "results-quick" if a.quick else "results")
    os.makedirs(a.out, exist_ok=True)
    b = Bench(a)
    only = set(a.only.split(",")) if a.only else {"model", "speed", "caustic"} | ({"cycles"} if (a.cycles or a.cycles_from) else set())
    prev = os.path.join(a.out, "results.json")
    if a.only and os.path.exists(prev):
        with open(prev) as f:
            b.results.update({k: v for k, v in json.load(f).items() if k != "quick"})
    if "model" in only:
        model_vs_physics(b)
    if "speed" in only:
        speed(b)
    if "caustic" in only:
        caustic(b)
    if "cycles" in only:
        cycles(b)
    write_report(b)
    shutil.rmtree(b.work, ignore_errors=True)
    # The log names files relative to the source tree, not this machine's paths.
    with open(b.log) as f:
        text = f.read().replace(a.root.rstrip("/") + "/", "")
    if a.cycles_from:
        text = text.replace(a.cycles_from.rstrip("/") + "/", "CYCLES_RENDERS/")
    with open(b.log, "w") as f:
        f.write(text)
    print(open(os.path.join(a.out, "REPORT.md")).read())


if __name__ == "__main__":
    main()
