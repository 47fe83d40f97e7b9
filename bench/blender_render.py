# Blender's own route for `keybake render POSES -o f_%04d.png --frames 0:1`: import one pose
# and render it with the Workbench engine (Blender's fastest, the OpenGL one) to a PNG.
# Used by bench/peers.sh.
#
#   blender -b --factory-startup --python bench/blender_render.py -- \
#       OUT.png POSE.ply [POSE2.ply --frames N] [--width 1280] [--height 720] [--up z|y]
#
# With a second pose and --frames N, the second pose becomes a shape key whose value goes
# from 0 to 1 over N frames, and each frame is rendered to OUT_0000.png, OUT_0001.png, ...:
# an animation, the geometry changing every frame as in `keybake render`. It prints the
# seconds per frame of frames 2..N (the first one compiles shaders and builds caches).
#
# The camera looks at the mesh from the front (-Y for Z-up poses, +Z for Y-up ones), 10
# degrees above the horizon, 35 degree vertical field of view, framed to the bounding box:
# keybake render's default view. Workbench needs an OpenGL context: where Blender cannot
# make one headless, run it under xvfb-run (peers.sh retries so when a headless run fails).
import math
import os
import sys
import time

import bpy
from mathutils import Euler, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import import_ply  # noqa: E402


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    opts = {"--width": 1280, "--height": 720, "--up": "z", "--frames": 1}
    rest = []
    i = 0
    while i < len(argv):
        if argv[i] in opts:
            opts[argv[i]] = argv[i + 1] if argv[i] == "--up" else int(argv[i + 1])
            i += 2
        else:
            rest.append(argv[i])
            i += 1
    frames = opts["--frames"]
    if len(rest) not in (2, 3) or (len(rest) == 3) != (frames > 1):
        sys.stderr.write("usage: blender -b --factory-startup --python blender_render.py -- "
                         "OUT.png POSE.ply [POSE2.ply --frames N] [--width N] [--height N] "
                         "[--up z|y]\n")
        sys.exit(2)
    return rest[0], rest[1:], frames, opts["--width"], opts["--height"], opts["--up"]


def main():
    out, poses, frames, width, height, up = parse_args()
    t0 = time.perf_counter()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)

    obj = import_ply(poses[0])
    key = None
    if len(poses) == 2:
        other = import_ply(poses[1])
        if len(other.data.vertices) != len(obj.data.vertices):
            raise RuntimeError("%s and %s differ in vertex count" % (poses[0], poses[1]))
        co = [0.0] * (3 * len(other.data.vertices))
        other.data.vertices.foreach_get("co", co)
        obj.shape_key_add(name="Basis", from_mix=False)
        key = obj.shape_key_add(name="pose_2", from_mix=False)
        key.data.foreach_set("co", co)
        mesh = other.data
        bpy.data.objects.remove(other, do_unlink=True)
        bpy.data.meshes.remove(mesh)
    # Shade Smooth (the importer leaves faces flat; keybake shades with vertex normals).
    obj.data.polygons.foreach_set("use_smooth", [True] * len(obj.data.polygons))
    obj.data.update()
    if up == "y":  # show Y-up poses upright in Blender's Z-up world
        obj.rotation_euler = Euler((math.radians(90), 0, 0))
    bpy.context.view_layer.update()
    t_import = time.perf_counter()

    scene = bpy.context.scene
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGBA'
    scene.render.filepath = out
    scene.display.shading.light = 'STUDIO'
    scene.display.shading.color_type = 'VERTEX' if obj.data.color_attributes else 'MATERIAL'

    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = 'VERTICAL'
    cam_data.angle_y = math.radians(35)
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    # Front view, 10 degrees up: rotation (90 - 10) about X looks along +Y, slightly down.
    cam.rotation_euler = Euler((math.radians(80), 0, 0))
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    flat = [x for c in corners for x in c]
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    location, _scale = cam.camera_fit_coords(depsgraph, flat)
    cam.location = location

    if key is None:
        bpy.ops.render.render(write_still=True)
        t_render = time.perf_counter()
        sys.stderr.write("blender_render: %d vertices, import %.2f s, render %.2f s -> %s\n"
                         % (len(obj.data.vertices), t_import - t0, t_render - t_import, out))
        return
    stem = out[:-4] if out.lower().endswith(".png") else out
    t_first = t_import
    for f in range(frames):
        key.value = f / (frames - 1)
        scene.render.filepath = "%s_%04d.png" % (stem, f)
        bpy.ops.render.render(write_still=True)
        if f == 0:
            t_first = time.perf_counter()
    t_render = time.perf_counter()
    sys.stderr.write("blender_render: %d vertices, import %.2f s, first frame %.2f s, "
                     "per frame %.3f s (frames 2..%d) -> %s_####.png\n"
                     % (len(obj.data.vertices), t_import - t0, t_first - t_import,
                        (t_render - t_first) / (frames - 1), frames, stem))


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
