"""keybake: keyframe poses in, interpolated frames out (docs/python.md).

The engine of the keybake command line, with numpy arrays in and out:

    import keybake
    poses = keybake.read_poses("poses/")              # or keybake.Poses.from_arrays(...)
    frames = keybake.bake(poses, scheme="bezier2", fps=30)   # (frames, vertices, 3) float32
    for f, t, positions in keybake.frames(poses):     # one frame at a time, memory flat
        ...
    summary = keybake.write(poses, "anim.glb")        # the bytes `keybake bake` writes

Errors: keybake.InputError (a ValueError) for bad input or usage, keybake.UnavailableError
for a missing device or feature, OSError when an output cannot be written. Ctrl-C raises
KeyboardInterrupt and leaves no partial file.
"""

from ._keybake import (  # noqa: F401  (the public API)
    FrameIterator,
    InputError,
    Poses,
    UnavailableError,
    __version__,
    bake,
    degree,
    frames,
    has_cuda,
    has_render,
    key_times,
    read_poses,
    schemes,
    segment_times,
    timeline,
    weights,
    write,
)

if has_render:
    from ._keybake import render  # noqa: F401

    __all__ = ["render"]
else:
    __all__ = []

# Shown as keybake.InputError (not keybake._keybake.InputError) in tracebacks and help().
for _cls in (FrameIterator, InputError, Poses, UnavailableError):
    _cls.__module__ = __name__
del _cls

__all__ += [
    "FrameIterator",
    "InputError",
    "Poses",
    "UnavailableError",
    "__version__",
    "bake",
    "degree",
    "frames",
    "has_cuda",
    "has_render",
    "key_times",
    "read_poses",
    "schemes",
    "segment_times",
    "timeline",
    "weights",
    "write",
]
