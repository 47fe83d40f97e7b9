# Checks a keybake glTF in Blender 3.4 (by hand; Blender is not needed by the tests):
#   keybake bake POSES -o wave.glb && keybake bake POSES -o f/f_%04d.ply
#   blender -b --factory-startup --python scripts/blender-check-gltf.py -- wave.glb f/f_0017.ply
# Imports the glb with Blender's own importer (scene at 30 fps, keybake's default), prints
# the shape-key count and action, and the largest difference between Blender's evaluated
# mesh at frame 17 and keybake's PLY of frame 17 (binary, float xyz + uchar RGBA).
import numpy
if not hasattr(numpy, "bool"): numpy.bool = bool  # Blender 3.4 importer vs numpy 1.24
import bpy, sys, struct
glb, ply = sys.argv[-2], sys.argv[-1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = 30
bpy.ops.import_scene.gltf(filepath=glb)
obj = [o for o in bpy.context.scene.objects if o.type == 'MESH'][0]
keys = obj.data.shape_keys.key_blocks
print("shape keys", len(keys) - 1, "action", obj.data.shape_keys.animation_data.action.name if obj.data.shape_keys.animation_data else None)
scene = bpy.context.scene
scene.render.fps = 30
frame = 17
# read our PLY frame (binary LE, float xyz + uchar rgba)
data = open(ply, 'rb').read()
h = data.index(b'end_header\n') + 11
for bf in (frame, frame + 1):
  scene.frame_set(bf)
  dg = bpy.context.evaluated_depsgraph_get()
  ev = obj.evaluated_get(dg).to_mesh()
  n = len(ev.vertices)
  worst = 0
  for i in range(n):
      x, y, z, = struct.unpack_from('<3f', data, h + 16 * i)
      # glTF Y-up -> Blender Z-up: (x, y, z) -> (x, -z, y)
      v = ev.vertices[i].co
      worst = max(worst, abs(v.x - x), abs(v.y + z), abs(v.z - y))
  print("blender frame", bf, "keybake frame", frame, "vertices", n, "max abs diff", worst, "frame_start", scene.frame_start)
