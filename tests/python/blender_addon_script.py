"""The Blender add-on, headless: blender -b --factory-startup --python this -- ADDON.py

Installs and enables blender/keybake_blender.py as a user would (Preferences > Add-ons >
Install), builds a pose set in code (a bending tube, as test_module.py), runs the operator on
the selected objects and checks the evaluated mesh at several frames against keybake.bake.
tests/python/blender_addon_test.sh runs it (KEYBAKE_PYTHONPATH: the module's folder)."""

import json
import os
import shutil
import struct
import sys
import tempfile
import traceback

import bpy
import numpy as np

addon_file = sys.argv[sys.argv.index("--") + 1]
sys.path[:0] = [p for p in os.environ["KEYBAKE_PYTHONPATH"].split(os.pathsep) if p]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # conftest.tube
import keybake  # noqa: E402
from conftest import tube  # noqa: E402

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def clear_scene():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)


def make_poses(positions, faces, uvs=None, names=None):
    objects = []
    for k, p in enumerate(positions):
        name = names[k] if names else f"pose_{k + 1}"
        mesh = bpy.data.meshes.new(name)
        mesh.from_pydata([tuple(v) for v in p], [], [tuple(f) for f in faces])
        if uvs is not None:
            layer = mesh.uv_layers.new(name="UVMap")
            corner = np.array([uvs[v] for f in faces for v in f], dtype=np.float32)
            layer.data.foreach_set("uv", corner.ravel())
        mesh.update()
        obj = bpy.data.objects.new(name, mesh)
        obj.location = (2.0 * k, 0, 0)  # poses side by side, as they are modelled
        bpy.context.collection.objects.link(obj)
        objects.append(obj)
    return objects


def select(objects):
    for o in bpy.context.scene.objects:
        o.select_set(False)
    bpy.context.view_layer.update()
    for o in objects:  # one at a time: the add-on records the selection order
        o.select_set(True)
        bpy.context.view_layer.objects.active = o
        bpy.context.view_layer.update()


def evaluated(obj, frame):
    bpy.context.scene.frame_set(frame)
    eo = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = eo.to_mesh()
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    eo.to_mesh_clear()
    return co.reshape(-1, 3)


def bake_into_shape_keys(scheme, curve, order="NAME", times="", fps=24.0):
    s = bpy.context.scene.keybake
    s.scheme, s.curve, s.order, s.output, s.times, s.fps = scheme, curve, order, "SHAPE_KEYS", times, fps
    s.frame_start = 1
    before = set(bpy.data.objects)
    result = bpy.ops.keybake.bake()
    check(result == {"FINISHED"}, f"{scheme} {curve}: the operator finished ({result})")
    made = [o for o in bpy.data.objects if o not in before]
    check(len(made) == 1, f"{scheme} {curve}: one new object")
    return made[0]


def compare(obj, expected, tolerance, what):
    worst = 0.0
    frames = sorted({0, 1, 5, 11, len(expected) // 2, len(expected) - 2, len(expected) - 1})
    for f in frames:
        worst = max(worst, float(np.abs(evaluated(obj, 1 + f) - expected[f]).max()))
    check(worst < tolerance, f"{what}: evaluated mesh at frames {frames} within {tolerance} of "
                             f"keybake.bake (worst {worst:.2e})")


def main(tmp):
    bpy.ops.preferences.addon_install(filepath=addon_file)
    bpy.ops.preferences.addon_enable(module="keybake_blender")
    check(hasattr(bpy.ops.keybake, "bake") and hasattr(bpy.context.scene, "keybake"),
          "the add-on installs and enables from its file")

    positions, faces, uvs, _ = tube(rings=24, around=16, poses=5)
    clear_scene()
    objects = make_poses(positions, faces, uvs)
    poses = keybake.Poses.from_arrays(positions.astype(np.float32), faces)

    select(objects)
    for scheme, curve, tolerance in [("bezier2", "SAMPLED", 1e-5), ("catmull-rom", "EXACT", 1e-4),
                                     ("bezier2", "EXACT", 1e-4), ("bspline", "EXACT", 1e-4),
                                     ("linear", "SAMPLED", 1e-5)]:
        obj = bake_into_shape_keys(scheme, curve)
        expected = keybake.bake(poses, scheme=scheme, fps=24)
        check(len(obj.data.shape_keys.key_blocks) == 5, f"{scheme} {curve}: basis + 4 shape keys")
        check(bpy.context.scene.frame_end == len(expected), f"{scheme} {curve}: scene frames 1..{len(expected)}")
        r = bpy.context.scene.render
        check(abs(r.fps / r.fps_base - 24.0) < 1e-9, f"{scheme} {curve}: the scene plays at 24 fps")
        compare(obj, expected, tolerance, f"{scheme} {curve}")
        bpy.data.objects.remove(obj)

    # Uneven keyframe times.
    times = "0,0.1,0.35,0.5,0.9"
    obj = bake_into_shape_keys("bezier2-through", "EXACT", times=times)
    compare(obj, keybake.bake(poses, scheme="bezier2-through", fps=24, times=[0, 0.1, 0.35, 0.5, 0.9]),
            1e-4, "bezier2-through EXACT, uneven times")
    bpy.data.objects.remove(obj)

    # Selection order: selected last to first, the keyframes run backwards.
    select(list(reversed(objects)))
    obj = bake_into_shape_keys("bezier2", "SAMPLED", order="SELECTION")
    backwards = keybake.Poses.from_arrays(positions[::-1].astype(np.float32), faces)
    compare(obj, keybake.bake(backwards, fps=24), 1e-5, "selection order")
    bpy.data.objects.remove(obj)

    # The global Bezier of 5 keys is degree 4: exact curves are refused with the reason.
    select(objects)
    s = bpy.context.scene.keybake
    s.scheme, s.curve = "bezier", "EXACT"
    try:
        bpy.ops.keybake.bake()
        check(False, "bezier EXACT over 5 keys is refused")
    except RuntimeError as e:
        check("degree 4" in str(e), f"bezier EXACT over 5 keys is refused: {e}")

    # To a file through keybake.write: a .glb with the UVs, 4 targets and the animation.
    s.scheme, s.output, s.filepath, s.fps, s.times = "bezier2", "FILE", os.path.join(tmp, "anim.glb"), 30.0, ""
    check(bpy.ops.keybake.bake() == {"FINISHED"}, "glb output finished")
    data = open(os.path.join(tmp, "anim.glb"), "rb").read()
    n = struct.unpack("<I", data[12:16])[0]
    gltf = json.loads(data[20:20 + n])
    prim = gltf["meshes"][0]["primitives"][0]
    check(len(prim["targets"]) == 4 and "TEXCOORD_0" in prim["attributes"] and gltf["animations"],
          "glb: 4 morph targets, TEXCOORD_0, an animation")
    # Blender is Z-up, glTF Y-up: the base is pose 0 turned (x, y, z) -> (x, z, -y), as
    # Blender's own exporter writes it.
    base = gltf["accessors"][prim["attributes"]["POSITION"]]
    p0 = positions[0].astype(np.float32)
    turned = np.stack([p0[:, 0], p0[:, 2], -p0[:, 1]], axis=1)
    check(np.allclose(base["min"], turned.min(axis=0), atol=1e-6)
          and np.allclose(base["max"], turned.max(axis=0), atol=1e-6),
          f"glb: Y-up ({base['min']} .. {base['max']})")
    # Duration and Times together are refused (keybake bake refuses --duration with --times).
    s.duration, s.times = 2.0, "0,1,2,3,4"
    try:
        bpy.ops.keybake.bake()
        check(False, "Duration with Times is refused")
    except RuntimeError as e:
        check("Duration and Times" in str(e), f"Duration with Times is refused: {e}")
    s.duration, s.times = 0.0, ""

    # Blender's numbered names are the shape keys' names as they are, and the first pose's
    # own shape keys are not carried over: basis + one key per other pose.
    named = make_poses(positions, faces, names=["Pose", "Pose.001", "Pose.002", "Pose.003", "Pose.004"])
    named[0].shape_key_add(name="Basis")
    named[0].shape_key_add(name="Smile")
    select(named)
    obj = bake_into_shape_keys("bezier2", "SAMPLED")
    check([k.name for k in obj.data.shape_keys.key_blocks]
          == ["Basis", "Pose.001", "Pose.002", "Pose.003", "Pose.004"],
          f"shape keys named after the poses ({[k.name for k in obj.data.shape_keys.key_blocks]})")
    compare(obj, keybake.bake(poses, fps=24), 1e-5, "poses with Blender's numbered names")
    bpy.data.objects.remove(obj)
    for o in named:
        bpy.data.objects.remove(o)

    # A pose whose faces differ is refused naming it.
    bad = make_poses(positions[:1], [f[::-1] for f in faces], names=["odd_pose"])
    select(objects[:2] + bad)
    s.output = "SHAPE_KEYS"
    try:
        bpy.ops.keybake.bake()
        check(False, "a pose with other faces is refused")
    except RuntimeError as e:
        check("odd_pose" in str(e) and "faces differ" in str(e), f"a pose with other faces is refused: {e}")


scratch = tempfile.mkdtemp(prefix="keybake_blender_")
try:
    main(scratch)
except Exception:
    traceback.print_exc()
    failures.append("exception")
finally:
    shutil.rmtree(scratch, ignore_errors=True)
print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
