# Imports a keybake glTF with Blender's own importer (3.4) and prints what it made of the
# appearance: the UV maps, the first UVs, the image textures of the material and the shape
# keys. By hand (docs/appearance.md):
#   blender -b --factory-startup --python scripts/blender-check-appearance.py -- out/a.glb
import numpy
if not hasattr(numpy, "bool"): numpy.bool = bool  # Blender 3.4's importer vs numpy 1.24
import bpy, sys
path = sys.argv[-1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
obj = [o for o in bpy.context.scene.objects if o.type == 'MESH'][0]
mesh = obj.data
uvs = mesh.uv_layers[0].data if mesh.uv_layers else []
first = " ".join(str(tuple(round(c, 4) for c in uvs[i].uv)) for i in range(min(3, len(uvs))))
images = [n.image for n in obj.active_material.node_tree.nodes if n.type == 'TEX_IMAGE' and n.image]
keys = len(mesh.shape_keys.key_blocks) - 1 if mesh.shape_keys else 0
print("UV maps %s; first UVs %s; image textures %s %s; shape keys %d" % (
    [uv.name for uv in mesh.uv_layers], first, [i.name for i in images],
    " ".join("%dx%d" % tuple(i.size) for i in images), keys))
