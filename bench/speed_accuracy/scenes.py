"""The scenes the report renders, written as dropref-scene/1 files
(docs/scene.md) into the report's folder, so every figure can be
re-rendered by hand with the command the report prints beside it.

Each scene is a plain dict; `write_scene` stores it. Sizes come from the
run's profile (tiny / quick / full), so one definition serves all three.
"""
import copy
import json
import math
import os
import random


def _cluster(count, seed):
    """Droplets in a loose cloud in front of a box on a ground plane: radii
    0.03..0.22, a fifth of them sunk into the ground up to a cap (the
    culling pass's known artefact: a droplet crossing an opaque surface,
    its nearest point under it), overlapping in depth so several
    translucent layers stack along many rays."""
    rng = random.Random(seed)
    drops = []
    while len(drops) < count:
        r = math.exp(rng.uniform(math.log(0.03), math.log(0.22)))
        x = rng.uniform(-0.9, 0.9)
        z = rng.uniform(-0.6, 0.6)
        # a fifth of them sunk into the ground, a cap showing
        if rng.random() < 0.2:
            y = r * rng.uniform(-0.7, 0.3)
        else:
            y = rng.uniform(r, 1.1)
        drops.append([round(x, 6), round(y, 6), round(z, 6), round(r, 6)])
    return drops


def knobs_scene(width, height, droplets=60, seed=7):
    """The scene of the oracle's and the method's knobs: a cloud of
    droplets large on screen (about 4..50 px radius at 320x240), lit from
    behind and the side so the shadow sides (refracted light, the entry
    solve) face the camera, a sky with a sun, translucent layers over a
    ground and a box. env_refraction is off so the K layers matter (with it
    on only the first layer is shaded, docs/model.md §9)."""
    return {
        "format": "dropref-scene/1",
        "camera": {"type": "perspective", "position": [0.25, 0.85, 3.2],
                   "look_at": [0, 0.45, 0], "up": [0, 1, 0], "fov_y_degrees": 40,
                   "near": 0.05, "far": 60, "width": width, "height": height},
        "liquid": {"n": 1.33, "absorption": [0.6, 0.2, 0.08],
                   "diffuse": [0.08, 0.1, 0.12], "roughness": 0.15,
                   "specular_weight": 1.0},
        "light": {"direction": [0.55, -0.45, 0.7], "intensity": [3.0, 2.9, 2.7]},
        "environment": {"type": "sky", "zenith": [0.15, 0.3, 0.8],
                        "horizon": [0.8, 0.85, 0.9], "ground": [0.22, 0.2, 0.18],
                        "sun": {"direction": [-0.55, 0.45, -0.7],
                                "angular_radius_degrees": 2.0,
                                "radiance": [40, 38, 34]}},
        "objects": [
            {"type": "ground", "height": 0, "extent": 20, "albedo": [0.3, 0.3, 0.32]},
            {"type": "box", "center": [0.1, 0.35, -1.3], "size": [1.4, 0.7, 0.4],
             "albedo": [0.7, 0.25, 0.1]},
        ],
        "droplets": _cluster(droplets, seed),
        "effects": {"env_refraction": False},
        "render": {"spp": 4, "seed": 1, "layers": 4, "lod_dp": 0.5,
                   "silhouette": "exact", "hemisphere_pole": "eye"},
    }


def lod_scene(width, height):
    """Orthographic droplets of radii 2..~h/5 px in a grid, none touching:
    each one's outline is measured on its own (coverage A and id.id). Dark
    constant environment: only the outline matters here."""
    ortho_height = 2.0
    px = ortho_height / height  # world units per pixel
    aspect = width / height
    radii_px = []
    r = 2.0
    while r <= height / 5.0:
        radii_px.append(r)
        r *= 1.5
    cols = max(1, int(math.ceil(math.sqrt(len(radii_px) * aspect))))
    rows = int(math.ceil(len(radii_px) / cols))
    cell_w = ortho_height * aspect / cols
    cell_h = ortho_height / rows
    drops = []
    for i, rp in enumerate(radii_px):
        cx = -ortho_height * aspect / 2 + cell_w * (i % cols + 0.5)
        cy = ortho_height / 2 - cell_h * (i // cols + 0.5)
        rw = min(rp * px, 0.45 * min(cell_w, cell_h))
        # an off-grid sub-pixel offset so no outline sits on pixel edges
        drops.append([round(cx + 0.37 * px, 7), round(cy + 0.21 * px, 7), 0.0, round(rw, 7)])
    return {
        "format": "dropref-scene/1",
        "camera": {"type": "orthographic", "position": [0, 0, 10], "look_at": [0, 0, 0],
                   "up": [0, 1, 0], "ortho_height": ortho_height, "near": 1, "far": 20,
                   "width": width, "height": height},
        "liquid": {"n": 1.33, "absorption": [0.5, 0.2, 0.1], "diffuse": [0.2, 0.2, 0.2]},
        "light": {"direction": [0.3, -0.5, -0.8], "intensity": [2, 2, 2]},
        "environment": {"type": "constant", "color": [0.05, 0.05, 0.05]},
        "droplets": drops,
        "render": {"spp": 16, "seed": 2, "layers": 1, "lod_dp": 0.5,
                   "silhouette": "hemisphere"},
    }


def with_render(scene, **render):
    """A copy of `scene` with keys of its render block replaced."""
    s = copy.deepcopy(scene)
    s.setdefault("render", {}).update(render)
    return s


def with_effects(scene, **effects):
    """A copy of `scene` with effect switches set (docs/scene.md Effects)."""
    s = copy.deepcopy(scene)
    s.setdefault("effects", {}).update(effects)
    return s


def out_of_view(scene):
    """The same droplets moved behind the camera: the same BVH, no droplet
    on screen (the floor under the cost of the droplets' shading)."""
    s = copy.deepcopy(scene)
    s["droplets"] = [[x, y, z + 50.0, r] for x, y, z, r in s["droplets"]]
    return s


EFFECTS = ["front_diffuse", "front_specular", "back_diffuse", "back_specular",
           "light_refraction", "fresnel", "absorption", "env_reflection",
           "env_refraction"]


def write_scene(scene, path):
    """Writes the scene (sorted keys, one line per top-level key)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    os.replace(path + ".tmp", path)
    return path
