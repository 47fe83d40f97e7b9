"""keybake for Blender: bake the selected pose meshes into an animated shape-key object, or into
a .glb / per-frame files, with keybake's engine (docs/python.md#blender).

Install: Edit > Preferences > Add-ons > Install... and pick this file; then enable "keybake".
The add-on imports the keybake Python module: installed where Blender's Python finds it, or
found through the add-on's preference "keybake module folder" (the folder holding keybake/,
e.g. keybake's build/python) or the KEYBAKE_PYTHONPATH environment variable.

Use: select two or more mesh objects of the same topology (the keyframe poses), open the
sidebar (N) > keybake, pick the scheme, timing and output, and press Bake.
"""

bl_info = {
    "name": "keybake",
    "author": "keybake",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > keybake",
    "description": "Bake in-between frames of keyframe pose meshes (Bezier and more schemes)",
    "category": "Animation",
}

import os
import re
import sys

import bpy
import numpy as np

SCHEMES = [
    ("bezier2", "Bezier (chained quadratic)", "The paper's method: quadratic Bezier over keyframe triples"),
    ("bezier2-through", "Bezier through keys", "Quadratic Bezier segments that pass through every keyframe"),
    ("bezier", "Bezier (global)", "One Bezier curve of degree p - 1 over all keyframes"),
    ("linear", "Linear", "Straight blends between neighbouring keyframes"),
    ("catmull-rom", "Catmull-Rom", "Cubic spline through every keyframe"),
    ("bspline", "B-spline", "Uniform cubic B-spline: smooth, approximating"),
]


def import_keybake():
    """The keybake module, from sys.path, the add-on preference or KEYBAKE_PYTHONPATH."""
    try:
        import keybake
        return keybake
    except ImportError:
        pass
    folders = []
    addon = bpy.context.preferences.addons.get(__name__)
    if addon and addon.preferences.module_path:
        folders.append(bpy.path.abspath(addon.preferences.module_path))
    folders += [p for p in os.environ.get("KEYBAKE_PYTHONPATH", "").split(os.pathsep) if p]
    for folder in folders:
        if os.path.isdir(os.path.join(folder, "keybake")) and folder not in sys.path:
            sys.path.append(folder)
    try:
        import keybake
        return keybake
    except ImportError as e:
        raise RuntimeError(
            "the keybake Python module was not found: set its folder (keybake's build/python, "
            "or the site-packages it was installed into) in the add-on's preferences, or "
            "KEYBAKE_PYTHONPATH (" + str(e) + ")") from e


def natural_key(name):
    """'pose_2' < 'pose_10', as keybake orders the files of a directory."""
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", name) if t]


# Selection order: Blender does not keep it, so the add-on records it as objects get selected.
_selection_order = []


def _track_selection(scene, depsgraph=None):
    selected = {o.name for o in scene.objects if o.select_get()}
    _selection_order[:] = [n for n in _selection_order if n in selected]
    for o in scene.objects:
        if o.name in selected and o.name not in _selection_order:
            _selection_order.append(o.name)


def ordered_poses(context, order):
    objects = [o for o in context.selected_objects if o.type == "MESH"]
    if order == "NAME":
        return sorted(objects, key=lambda o: natural_key(o.name))
    _track_selection(context.scene)
    rank = {n: i for i, n in enumerate(_selection_order)}
    return sorted(objects, key=lambda o: (rank.get(o.name, len(rank)), natural_key(o.name)))


def mesh_arrays(obj):
    """(positions (m, 3), loop vertex indices, loop starts, loop totals) of obj's mesh, in its
    own coordinates."""
    mesh = obj.data
    m, loops, faces = len(mesh.vertices), len(mesh.loops), len(mesh.polygons)
    co = np.empty(3 * m, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    corners = np.empty(loops, dtype=np.int64)
    mesh.loops.foreach_get("vertex_index", corners)
    starts = np.empty(faces, dtype=np.int64)
    totals = np.empty(faces, dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    return co.reshape(m, 3), corners, starts, totals


def pose_set(keybake, objects, with_uvs):
    """keybake.Poses of the objects, checked to share vertices and faces like keybake's readers."""
    first = mesh_arrays(objects[0])
    positions = [first[0]]
    for obj in objects[1:]:
        a = mesh_arrays(obj)
        if len(a[0]) != len(first[0]):
            raise keybake.InputError(
                f"{obj.name}: vertex count {len(a[0])} vs {len(first[0])} in {objects[0].name} "
                "(all poses must share vertices and faces)")
        if not all(np.array_equal(x, y) for x, y in zip(a[1:], first[1:])):
            raise keybake.InputError(
                f"{obj.name}: faces differ from {objects[0].name} "
                "(all poses must share vertices and faces)")
        positions.append(a[0])
    _, corners, starts, totals = first
    order = np.argsort(starts, kind="stable")  # faces in loop order
    faces = [corners[s:s + t] for s, t in zip(starts[order], totals[order])]
    corner_uvs = None
    layer = objects[0].data.uv_layers.active
    if with_uvs and layer is not None:
        uv = np.empty(2 * len(corners), dtype=np.float32)
        layer.data.foreach_get("uv", uv)
        uv = uv.reshape(-1, 2)
        corner_uvs = np.concatenate([uv[s:s + t] for s, t in zip(starts[order], totals[order])])
    return keybake.Poses.from_arrays(np.array(positions), faces, corner_uvs=corner_uvs,
                                     names=[o.name for o in objects])


def timing(keybake, settings):
    """(duration, times) of the panel: a Duration and Times together are refused, as keybake
    bake refuses --duration with --times (one would be ignored)."""
    times = None
    if settings.times.strip():
        times = [float(x) for x in re.split(r"[,\s]+", settings.times.strip())]
    if times is not None and settings.duration > 0:
        raise keybake.InputError("Duration and Times: give one of them (Times sets the keyframe "
                                 "times; set Duration to 0)")
    duration = settings.duration if settings.duration > 0 else None
    return duration, times


def bezier_handles(keybake, scheme, keys, k, a, b):
    """The cubic of weight k on [a, b] as Bezier ordinates (P0, P1, P2, P3) at a, a + h/3,
    a + 2h/3, b: exact for weights of degree <= 3."""
    def w(t):
        return dict(keybake.weights(scheme, keys, t)).get(k, 0.0)
    h = b - a
    # The weight at the four points, then the Bernstein basis solved for the control values.
    eps = 1e-9 * h  # sample just inside the piece: at a boundary the neighbour piece may differ
    ts = [a + eps, a + h / 3, a + 2 * h / 3, b - eps]
    ss = [(t - a) / h for t in ts]
    basis = np.array([[(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s * s * (1 - s), s ** 3] for s in ss])
    return np.linalg.solve(basis, np.array([w(t) for t in ts]))


def add_shape_key_object(keybake, context, objects, poses, settings):
    """A new object with pose 0 as its basis and one shape key per other keyframe, whose Value
    curves are the scheme's weights: the evaluated mesh at scene frame start + f is keybake's
    frame f (sampled: a key per frame; exact: Bezier keys at the scheme's piece boundaries)."""
    duration, times = timing(keybake, settings)
    keys = keybake.key_times(poses, duration=duration, times=times)
    scheme, fps, start = settings.scheme, settings.fps, settings.frame_start
    if settings.curve == "EXACT" and keybake.degree(scheme, poses.count) > 3:
        raise keybake.InputError(
            f"exact curves need weights of degree <= 3; {scheme} over {poses.count} keyframes "
            f"has degree {keybake.degree(scheme, poses.count)}: use sampled curves")
    src = objects[0]
    mesh = src.data.copy()
    mesh.name = src.name + "_keybake"
    obj = bpy.data.objects.new(src.name + "_keybake", mesh)
    obj.matrix_world = src.matrix_world.copy()
    context.collection.objects.link(obj)
    if mesh.shape_keys:  # the first pose's own shape keys are not keyframes: dropped
        obj.shape_key_clear()
    basis = obj.shape_key_add(name="Basis", from_mix=False)
    basis.data.foreach_set("co", poses.positions[0].ravel())
    obj.data.shape_keys.use_relative = True
    action = bpy.data.actions.new(obj.name + "_weights")
    obj.data.shape_keys.animation_data_create().action = action
    # F(t) = sum_k w_k(t) K_k = K_0 + sum_{k>=1} w_k(t) (K_k - K_0), since the weights sum to 1.
    for k in range(1, poses.count):
        # The pose object's name as it is ("Pose.003": Blender's numbered copies keep theirs).
        key = obj.shape_key_add(name=poses.names[k], from_mix=False)
        key.data.foreach_set("co", poses.positions[k].ravel())
        key.slider_min, key.slider_max = -10.0, 10.0  # catmull-rom and friends overshoot
        curve = action.fcurves.new(f'key_blocks["{key.name}"].value')
        if settings.curve == "SAMPLED":
            ts = keybake.timeline(poses, fps=fps, duration=duration, times=times)
            values = [dict(keybake.weights(scheme, keys, t)).get(k, 0.0) for t in ts]
            curve.keyframe_points.add(len(ts))
            co = np.empty(2 * len(ts))
            co[0::2] = start + np.arange(len(ts))
            co[1::2] = values
            curve.keyframe_points.foreach_set("co", co)
            for p in curve.keyframe_points:
                p.interpolation = "LINEAR"
        else:
            bounds = keybake.segment_times(scheme, keys)
            frame = [start + (t - keys[0]) * fps for t in bounds]
            curve.keyframe_points.add(len(bounds))
            points = curve.keyframe_points
            pieces = [bezier_handles(keybake, scheme, keys, k, a, b)
                      for a, b in zip(bounds[:-1], bounds[1:])]
            for i, p in enumerate(points):
                p.interpolation = "BEZIER"
                p.handle_left_type = p.handle_right_type = "FREE"
                value = pieces[i][0] if i < len(pieces) else pieces[-1][3]
                p.co = (frame[i], value)
                h = (frame[i + 1] - frame[i]) if i < len(pieces) else (frame[i] - frame[i - 1])
                hl = (frame[i] - frame[i - 1]) if i > 0 else h
                p.handle_right = (frame[i] + h / 3, pieces[i][1] if i < len(pieces) else value)
                p.handle_left = (frame[i] - hl / 3, pieces[i - 1][2] if i > 0 else value)
        curve.update()
    # The scene plays at the bake's rate (29.97: fps 30, fps_base 1.001).
    context.scene.render.fps = max(1, round(fps))
    context.scene.render.fps_base = context.scene.render.fps / fps
    context.scene.frame_start = start
    context.scene.frame_end = start + len(keybake.timeline(poses, fps=fps, duration=duration,
                                                           times=times)) - 1
    return obj


class KeybakePreferences(bpy.types.AddonPreferences):
    bl_idname = __name__
    module_path: bpy.props.StringProperty(
        name="keybake module folder", subtype="DIR_PATH",
        description="The folder holding the keybake package (keybake's build/python, or the "
                    "site-packages it was installed into), when Blender's Python does not find it")

    def draw(self, context):
        self.layout.prop(self, "module_path")


class KeybakeSettings(bpy.types.PropertyGroup):
    scheme: bpy.props.EnumProperty(name="Scheme", items=SCHEMES, default="bezier2")
    fps: bpy.props.FloatProperty(name="FPS", default=30.0, min=0.001, max=100000.0)
    duration: bpy.props.FloatProperty(
        name="Duration", default=0.0, min=0.0, unit="TIME_ABSOLUTE",
        description="Seconds from first to last keyframe (0: 0.2 s per keyframe interval)")
    times: bpy.props.StringProperty(
        name="Times", default="",
        description="Keyframe times in seconds, e.g. 0,0.25,0.4 (one per pose; empty: uniform)")
    order: bpy.props.EnumProperty(
        name="Order", default="NAME",
        items=[("NAME", "By name", "Keyframes in natural name order (pose_2 before pose_10)"),
               ("SELECTION", "By selection", "Keyframes in the order they were selected")])
    output: bpy.props.EnumProperty(
        name="Output", default="SHAPE_KEYS",
        items=[("SHAPE_KEYS", "Shape keys", "A new object with shape keys and animated values"),
               ("FILE", "File", "A .glb/.gltf, per-frame meshes (frame_%04d.ply) or .pc2")])
    curve: bpy.props.EnumProperty(
        name="Curves", default="SAMPLED",
        items=[("SAMPLED", "Sampled", "A linear key per frame"),
               ("EXACT", "Exact", "Bezier keys at the scheme's piece boundaries (degree <= 3)")])
    frame_start: bpy.props.IntProperty(name="Start frame", default=1)
    filepath: bpy.props.StringProperty(name="File", subtype="FILE_PATH", default="//anim.glb")


class KEYBAKE_OT_bake(bpy.types.Operator):
    """Bake the selected pose meshes with keybake"""
    bl_idname = "keybake.bake"
    bl_label = "Bake"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return sum(o.type == "MESH" for o in context.selected_objects) >= 2

    def execute(self, context):
        settings = context.scene.keybake
        try:
            keybake = import_keybake()
            objects = ordered_poses(context, settings.order)
            poses = pose_set(keybake, objects, with_uvs=settings.output == "FILE")
            if settings.output == "SHAPE_KEYS":
                obj = add_shape_key_object(keybake, context, objects, poses, settings)
                self.report({"INFO"}, f"keybake: {obj.name} from {poses.count} keyframes")
            else:
                duration, times = timing(keybake, settings)
                path = bpy.path.abspath(settings.filepath)
                # Blender is Z-up and glTF Y-up: keybake rotates the poses as Blender's own
                # glTF exporter does. Other files keep Blender's axes (a PC2 goes back into
                # Blender's Mesh Cache modifier).
                gltf = path.lower().endswith((".glb", ".gltf"))
                summary = keybake.write(poses, path, scheme=settings.scheme, fps=settings.fps,
                                        duration=duration, times=times, up="z" if gltf else "y")
                for w in summary["warnings"]:
                    self.report({"WARNING"}, w)
                self.report({"INFO"}, f"keybake: {summary['frames']} frames -> {path}")
        except (ValueError, RuntimeError, OSError) as e:
            self.report({"ERROR"}, f"keybake: {e}")
            return {"CANCELLED"}
        return {"FINISHED"}


class KEYBAKE_PT_panel(bpy.types.Panel):
    bl_label = "keybake"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "keybake"

    def draw(self, context):
        s = context.scene.keybake
        col = self.layout.column()
        for name in ("scheme", "fps", "duration", "times", "order", "output"):
            col.prop(s, name)
        if s.output == "SHAPE_KEYS":
            col.prop(s, "curve")
            col.prop(s, "frame_start")
        else:
            col.prop(s, "filepath")
        col.operator(KEYBAKE_OT_bake.bl_idname)


classes = (KeybakePreferences, KeybakeSettings, KEYBAKE_OT_bake, KEYBAKE_PT_panel)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.keybake = bpy.props.PointerProperty(type=KeybakeSettings)
    if _track_selection not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(_track_selection)


def unregister():
    if _track_selection in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(_track_selection)
    del bpy.types.Scene.keybake
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
