# Blender's own route for `keybake render POSES -o f_%04d.png --frames 0:1`: import one pose
# and render it with the Workbench engine (Blender's fastest, the OpenGL one) to a PNG.
# Used by bench/peers.sh.
#
#   blender -b --factory-startup --python bench/blender_render.py -- \
#       OUT.png POSE.ply [--width 1280] [--height 720] [--up z|y]
#
# The camera looks at the mesh from the front (-Y for Z-up poses, +Z for Y-up ones), 10
# degrees above the horizon, 35 degree vertical field of view, framed to the bounding box:
# keybake render's default view. Workbench needs an OpenGL context: where Blender cannot
# make one headless, run it under xvfb-run (peers.sh retries so when a headless run fails).
import math
import sys
import time

import bpy
from mathutils import Euler, Vector


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    opts = {"--width": 1280, "--height": 720, "--up": "z"}
    rest = []
    i = 0
    while i < len(argv):
        if argv[i] in opts:
            opts[argv[i]] = argv[i + 1] if argv[i] == "--up" else int(argv[i + 1])
            i += 2
        else:
            rest.append(argv[i])
            i += 1
    if len(rest) != 2:
        sys.stderr.write("usage: blender -b --factory-startup --python blender_render.py -- "
                         "OUT.png POSE.ply [--width N] [--height N] [--up z|y]\n")
        sys.exit(2)
    return rest[0], rest[1], opts["--width"], opts["--height"], opts["--up"]


def main():
    out, pose, width, height, up = parse_args()
    t0 = time.perf_counter()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)

    if hasattr(bpy.ops.import_mesh, "ply"):
        bpy.ops.import_mesh.ply(filepath=pose)
    else:  # Blender >= 4.0
        bpy.ops.wm.ply_import(filepath=pose)
    obj = bpy.context.selected_objects[0]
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

    bpy.ops.render.render(write_still=True)
    t_render = time.perf_counter()
    sys.stderr.write("blender_render: %d vertices, import %.2f s, render %.2f s -> %s\n"
                     % (len(obj.data.vertices), t_import - t0, t_render - t_import, out))


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
