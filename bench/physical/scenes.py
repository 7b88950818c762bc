"""scenes.py — the scenes of the physical bench, written as dropref scene
files (and, for the side-by-side run, a Blender script that builds the same
scene for Cycles).

The peers-like scene: a Lambert ground, droplets of water (n = 1.33, the
demo's absorption) in a box in front of the camera, the sun (0.2665°) and
the sky; 640 x 480. The droplet positions and radii come from a fixed seed,
so every count is the same scene with more droplets (radii scaled so the
droplets cover a similar part of the image)."""
import json
import math
import os
import random

SKY = {"zenith": [0.2, 0.38, 0.85], "horizon": [0.75, 0.82, 0.92], "ground": [0.12, 0.11, 0.1]}
LIGHT_DIR = [-0.45, -0.8, -0.4]
LIGHT_E = [3.0, 2.9, 2.7]
ABSORPTION = [0.45, 0.065, 0.02]
GROUND_ALBEDO = [0.35, 0.35, 0.33]


def droplets(count, seed=1):
    rng = random.Random(seed)
    base = 0.22 / count ** (1.0 / 3.0)
    out = []
    for _ in range(count):
        r = base * math.exp(0.35 * rng.gauss(0.0, 1.0))
        x = rng.uniform(-1.0, 1.0)
        y = rng.uniform(0.15, 1.1) if count > 1 else 0.45
        z = rng.uniform(-1.0, 0.6)
        if count == 1:
            x, z, r = 0.0, 0.0, 0.3
        out.append((x, y, z, r))
    return out


def write_peers(path, count, width=640, height=480, spp=4):
    """The peers-like scene with `count` droplets; returns the droplets."""
    drops = droplets(count)
    csv = os.path.splitext(path)[0] + ".csv"
    with open(csv, "w") as f:
        f.write("x,y,z,r\n")
        for d in drops:
            f.write("%.9g,%.9g,%.9g,%.9g\n" % d)
    norm = math.sqrt(sum(c * c for c in LIGHT_DIR))
    to_sun = [-c / norm for c in LIGHT_DIR]
    scene = {
        "format": "dropref-scene/1",
        "camera": {"type": "perspective", "position": [0.0, 0.9, 3.4], "look_at": [0.0, 0.5, 0.0],
                   "fov_y_degrees": 40, "near": 0.05, "far": 200, "width": width, "height": height},
        "liquid": {"n": 1.33, "absorption": ABSORPTION},
        "light": {"direction": LIGHT_DIR, "intensity": LIGHT_E, "angular_radius_degrees": 0.2665},
        "environment": dict({"type": "sky"}, **SKY,
                            sun={"direction": to_sun, "angular_radius_degrees": 0.2665,
                                 "radiance": [c / (math.pi * math.sin(math.radians(0.2665)) ** 2)
                                              for c in LIGHT_E]}),
        "objects": [{"type": "ground", "height": 0, "extent": 40, "albedo": GROUND_ALBEDO}],
        "droplets": {"file": os.path.basename(csv)},
        "render": {"spp": spp, "layers": 4},
    }
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return drops


def write_caustic(path, width=320, height=240, spp=16):
    """One droplet over the ground under the real sun, the camera on its
    shadow and the caustic it focuses."""
    scene = {
        "format": "dropref-scene/1",
        "camera": {"type": "perspective", "position": [2.2, 1.6, 2.0], "look_at": [0.55, 0.0, 0.0],
                   "fov_y_degrees": 30, "width": width, "height": height},
        "liquid": {"n": 1.33, "absorption": [0.05, 0.1, 0.2]},
        "light": {"direction": [1, -1, 0], "intensity": [3, 3, 3], "angular_radius_degrees": 0.2665},
        "environment": dict({"type": "sky"}, **SKY),
        "objects": [{"type": "ground", "height": 0, "extent": 50, "albedo": [0.8, 0.8, 0.8]}],
        "droplets": [[0, 0.8, 0, 0.5]],
        "render": {"spp": spp, "layers": 1},
    }
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)


BLENDER_SCRIPT = r'''
# Builds the peers-like scene for Cycles and renders it (blender -b -P).
import bpy, math, sys
argv = sys.argv[sys.argv.index("--") + 1:]
csv, out, spp, seeds, width, height = argv[0], argv[1], int(argv[2]), [int(v) for v in argv[3].split(",")], int(argv[4]), int(argv[5])
# "volume": absorption inside the droplets (Volume Absorption); without it
# the glass is clear. Cycles' scene set-up checks every object against
# every volume object, which takes ~20 minutes for 10^5 droplets, and the
# absorption over a droplet's chord is ~0.2 percent here.
volume = len(argv) > 6 and argv[6] == "volume"
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
cy = scene.cycles
cy.device = "CPU"
cy.samples = spp
cy.use_adaptive_sampling = False
cy.use_denoising = False
cy.max_bounces = 64
cy.diffuse_bounces = 8
cy.glossy_bounces = 64
cy.transmission_bounces = 64
cy.transparent_max_bounces = 64
cy.volume_bounces = 0
cy.caustics_reflective = True
cy.caustics_refractive = True
cy.blur_glossy = 0.0
cy.sample_clamp_direct = 0.0
cy.sample_clamp_indirect = 0.0
scene.render.threads_mode = "FIXED"
scene.render.threads = 2
scene.render.resolution_x = width
scene.render.resolution_y = height
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.filepath = out
scene.view_settings.view_transform = "Standard"
# dropref is y up; Blender is z up: (x, y, z) -> (x, -z, y).
def bl(p):
    return (p[0], -p[2], p[1])
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
scene.collection.objects.link(cam)
scene.camera = cam
cam.location = bl((0.0, 0.9, 3.4))
look = bl((0.0, 0.5, 0.0))
import mathutils
d = mathutils.Vector(look) - mathutils.Vector(cam.location)
cam.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()
cam.data.sensor_fit = "VERTICAL"
cam.data.angle = math.radians(40)
cam.data.clip_start = 0.05
cam.data.clip_end = 200
# World: the sky gradient, horizon + (zenith - horizon) sqrt(d.up) above, ground below.
world = bpy.data.worlds.new("sky")
scene.world = world
world.use_nodes = True
nt = world.node_tree
nt.nodes.clear()
tc = nt.nodes.new("ShaderNodeTexCoord")
sep = nt.nodes.new("ShaderNodeSeparateXYZ")
nt.links.new(tc.outputs["Generated"], sep.inputs[0])
mx = nt.nodes.new("ShaderNodeMath"); mx.operation = "MAXIMUM"; mx.inputs[1].default_value = 0.0
nt.links.new(sep.outputs["Z"], mx.inputs[0])
sq = nt.nodes.new("ShaderNodeMath"); sq.operation = "SQRT"
nt.links.new(mx.outputs[0], sq.inputs[0])
mix = nt.nodes.new("ShaderNodeMixRGB"); mix.blend_type = "MIX"
mix.inputs[1].default_value = (%(hor)s, 1)
mix.inputs[2].default_value = (%(zen)s, 1)
nt.links.new(sq.outputs[0], mix.inputs[0])
below = nt.nodes.new("ShaderNodeMath"); below.operation = "LESS_THAN"; below.inputs[1].default_value = 0.0
nt.links.new(sep.outputs["Z"], below.inputs[0])
mix2 = nt.nodes.new("ShaderNodeMixRGB"); mix2.blend_type = "MIX"
nt.links.new(below.outputs[0], mix2.inputs[0])
nt.links.new(mix.outputs[0], mix2.inputs[1])
mix2.inputs[2].default_value = (%(gnd)s, 1)
bg = nt.nodes.new("ShaderNodeBackground")
nt.links.new(mix2.outputs[0], bg.inputs["Color"])
wo = nt.nodes.new("ShaderNodeOutputWorld")
nt.links.new(bg.outputs[0], wo.inputs[0])
# The sun: Cycles' sun strength is the irradiance on a surface facing it.
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
scene.collection.objects.link(sun)
sun.data.energy = 1.0
sun.data.color = (%(e)s)
sun.data.angle = math.radians(2 * 0.2665)
ld = mathutils.Vector(bl(%(ldir)s)).normalized()
sun.rotation_euler = ld.to_track_quat("-Z", "Y").to_euler()
# Ground.
bpy.ops.mesh.primitive_plane_add(size=80)
ground = bpy.context.active_object
gm = bpy.data.materials.new("ground"); gm.use_nodes = True
gb = gm.node_tree.nodes["Principled BSDF"]
gb.inputs["Base Color"].default_value = (%(alb)s, 1)
gb.inputs["Specular"].default_value = 0.0
gb.inputs["Roughness"].default_value = 1.0
ground.data.materials.append(gm)
# Water: clear glass n = 1.33 with absorption inside (Volume Absorption,
# density x (1 - colour) = the absorption per unit length).
wm = bpy.data.materials.new("water"); wm.use_nodes = True
wn = wm.node_tree.nodes; wn.clear()
glass = wn.new("ShaderNodeBsdfGlass"); glass.distribution = "SHARP"; glass.inputs["IOR"].default_value = 1.33
glass.inputs["Color"].default_value = (1, 1, 1, 1)
absn = wn.new("ShaderNodeVolumeAbsorption")
absn.inputs["Density"].default_value = %(dens)r
absn.inputs["Color"].default_value = (%(acol)s, 1)
mo = wn.new("ShaderNodeOutputMaterial")
wm.node_tree.links.new(glass.outputs[0], mo.inputs["Surface"])
if volume:
    wm.node_tree.links.new(absn.outputs[0], mo.inputs["Volume"])
# One icosphere mesh (smooth, subdivision 3), instanced per droplet.
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.0)
proto = bpy.context.active_object
bpy.ops.object.shade_smooth()
proto.data.materials.append(wm)
mesh = proto.data
bpy.data.objects.remove(proto)
coll = scene.collection
rows = open(csv).read().split("\n")[1:]
for i, line in enumerate(rows):
    if not line.strip():
        continue
    x, y, z, r = (float(v) for v in line.split(","))
    ob = bpy.data.objects.new("d%%d" %% i, mesh)
    ob.location = bl((x, y, z))
    ob.scale = (r, r, r)
    coll.objects.link(ob)
import time
for seed in seeds:
    cy.seed = seed
    scene.render.filepath = out.replace("SEED", str(seed))
    t0 = time.time()
    bpy.ops.render.render(write_still=True)
    print("CYCLES_RENDER_SECONDS seed %%d %%.3f" %% (seed, time.time() - t0), flush=True)
'''


def write_blender_script(path):
    dens = max(ABSORPTION)
    text = BLENDER_SCRIPT % {
        "hor": ", ".join("%r" % c for c in SKY["horizon"]),
        "zen": ", ".join("%r" % c for c in SKY["zenith"]),
        "gnd": ", ".join("%r" % c for c in SKY["ground"]),
        "e": ", ".join("%r" % c for c in LIGHT_E),
        "ldir": repr(tuple(LIGHT_DIR)),
        "alb": ", ".join("%r" % c for c in GROUND_ALBEDO),
        "dens": dens,
        "acol": ", ".join("%r" % (1.0 - a / dens) for a in ABSORPTION),
    }
    with open(path, "w") as f:
        f.write(text)
