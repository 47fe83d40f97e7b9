# What bench/blender_shape_keys.py and bench/blender_render.py share (run inside Blender).
import bpy


def import_ply(path):
    """Imports one PLY and returns the new object (Blender 3.x's importer, or 4.x's)."""
    before = set(bpy.data.objects)
    if hasattr(bpy.ops.import_mesh, "ply"):
        bpy.ops.import_mesh.ply(filepath=path)
    else:  # Blender >= 4.0
        bpy.ops.wm.ply_import(filepath=path)
    new = [o for o in bpy.data.objects if o not in before]
    if len(new) != 1:
        raise RuntimeError("importing %s made %d objects" % (path, len(new)))
    return new[0]
