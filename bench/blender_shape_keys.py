# Blender's own route for what `keybake bake POSES -o anim.glb` does: the poses become shape
# keys of one mesh, their values are keyed over the timeline, and the glTF exporter writes
# the morph targets and their weight animation. Used by bench/peers.sh as the peer to beat
# (docs/performance.md#targets: keybake >= 20x faster).
#
#   blender -b --factory-startup --python bench/blender_shape_keys.py -- \
#       OUT.glb POSE1.ply POSE2.ply ... [--fps 30] [--interval-frames 6]
#
# Written for Blender 3.4 (Debian 12's package): bpy.ops.import_mesh.ply is the Python
# PLY importer there (4.x has bpy.ops.wm.ply_import, used when the old one is missing).
#
# Timeline: keybake's default (fps 30, 0.2 s per keyframe interval = 6 frames), keyframe k
# at frame 6k. Shape key k (the pose k, k >= 1; the Basis is pose 0) is keyed 0 -> 1 -> 0
# at frames 6(k-1), 6k, 6(k+1) with LINEAR interpolation, so every frame is the linear
# blend of its two neighbouring poses. The exporter samples the weights at every frame of
# the scene range (export_force_sampling), as keybake's default "sampled" glTF curve does.
#
# Needs python3-numpy (the Debian package's exporter imports it; apt does not pull it in).
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import import_ply  # noqa: E402


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    fps = 30
    interval = 6
    rest = []
    i = 0
    while i < len(argv):
        if argv[i] == "--fps":
            fps = int(argv[i + 1])
            i += 2
        elif argv[i] == "--interval-frames":
            interval = int(argv[i + 1])
            i += 2
        else:
            rest.append(argv[i])
            i += 1
    if len(rest) < 3:
        sys.stderr.write("usage: blender -b --factory-startup --python blender_shape_keys.py -- "
                         "OUT.glb POSE1.ply POSE2.ply ... [--fps N] [--interval-frames N]\n")
        sys.exit(2)
    return rest[0], rest[1:], fps, interval


def main():
    out, poses, fps, interval = parse_args()
    t0 = time.perf_counter()

    # An empty scene: --factory-startup still has the cube, the camera and the light.
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)

    base = import_ply(poses[0])
    mesh = base.data
    n = len(mesh.vertices)
    # Shade Smooth, as a user would for a scanned or simulated surface: the PLY importer
    # leaves faces flat, and the exporter would then split every vertex per face corner
    # (4x the vertices of keybake's glTF, which keeps the poses' shared vertex normals).
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    mesh.update()
    base.shape_key_add(name="Basis", from_mix=False)

    co = [0.0] * (3 * n)  # one reused buffer for foreach_get/foreach_set
    for k, path in enumerate(poses[1:], start=1):
        obj = import_ply(path)
        other = obj.data
        if len(other.vertices) != n:
            raise RuntimeError("%s has %d vertices, %s has %d"
                               % (path, len(other.vertices), poses[0], n))
        other.vertices.foreach_get("co", co)
        key = base.shape_key_add(name="pose_%02d" % (k + 1), from_mix=False)
        key.data.foreach_set("co", co)
        bpy.data.objects.remove(obj, do_unlink=True)
        bpy.data.meshes.remove(other)
    t_import = time.perf_counter()

    scene = bpy.context.scene
    scene.render.fps = fps
    scene.frame_start = 0
    scene.frame_end = interval * (len(poses) - 1)

    blocks = mesh.shape_keys.key_blocks
    for k in range(1, len(poses)):
        key = blocks[k]
        for frame, value in ((interval * (k - 1), 0.0), (interval * k, 1.0),
                             (interval * (k + 1), 0.0)):
            if frame > scene.frame_end:
                continue  # the last pose holds at the end
            key.value = value
            key.keyframe_insert("value", frame=frame)
    action = mesh.shape_keys.animation_data.action
    action.name = "morph"
    for fcurve in action.fcurves:
        for point in fcurve.keyframe_points:
            point.interpolation = 'LINEAR'
    t_key = time.perf_counter()

    bpy.context.view_layer.objects.active = base
    base.select_set(True)
    bpy.ops.export_scene.gltf(
        filepath=out,
        export_format='GLB',
        use_selection=False,
        export_apply=False,        # modifiers would drop the shape keys
        export_normals=True,
        export_morph=True,
        export_morph_normal=True,
        export_morph_tangent=False,
        export_materials='NONE',
        export_animations=True,
        export_frame_range=True,
        export_force_sampling=True,
        export_frame_step=1,
        export_yup=True,
    )
    t_export = time.perf_counter()
    sys.stderr.write("blender_shape_keys: %d poses x %d vertices: import %.2f s, keys %.2f s, "
                     "export %.2f s -> %s\n"
                     % (len(poses), n, t_import - t0, t_key - t_import, t_export - t_key, out))


try:
    main()
except Exception as exc:  # a failed script must fail the blender process
    import traceback
    traceback.print_exc()
    sys.exit(1)
