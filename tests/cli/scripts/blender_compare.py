# Run inside Blender: blender -b --factory-startup --python blender_compare.py -- FILE.glb SAMPLE.json MAX_MM
# Imports FILE.glb with Blender's own glTF importer and compares every joint of the
# imported armature, at every time of SAMPLE.json (`meihua sample --fps N --json`), with
# the sampler's joint positions. Prints the worst distance; exits 1 when it exceeds MAX_MM.
import json
import sys

import numpy

# Debian bookworm's numpy (1.24) no longer has numpy.bool, which Blender 3.4's glTF
# importer still uses; it was the builtin bool.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

import bpy  # noqa: E402  (after the numpy fix, which the importer needs at import)

args = sys.argv[sys.argv.index("--") + 1:]
glb, sample_json, max_mm = args[0], args[1], float(args[2])
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base  # the importer places keys at time * fps
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
if len(armatures) != 1:
    print("FAIL: expected one armature, found %d" % len(armatures))
    sys.exit(1)
arm = armatures[0]
reference = json.load(open(sample_json))
worst, worst_at, worst_joint, checked = 0.0, None, None, 0
for frame in reference["frames"]:
    t = frame["t"]
    f = t * fps
    scene.frame_set(int(f), subframe=f - int(f))
    for joint in frame["joints"]:
        head = arm.matrix_world @ arm.pose.bones[joint["name"]].head
        # Blender is +Z up; the importer maps glTF's (x, y, z) to (x, -z, y).
        gltf = (head.x, head.z, -head.y)
        d = sum((a - b) ** 2 for a, b in zip(gltf, joint["position"])) ** 0.5
        checked += 1
        if d > worst:
            worst, worst_at, worst_joint = d, t, joint["name"]
print("blender: %d joint positions at %d times; worst %.3f mm (%s at %.3f s)"
      % (checked, len(reference["frames"]), worst * 1000.0, worst_joint, worst_at or 0.0))
if checked == 0 or worst * 1000.0 > max_mm:
    print("FAIL: Blender plays the file more than %g mm from meihua sample" % max_mm)
    sys.exit(1)
