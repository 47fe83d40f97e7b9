# Type stubs of the keybake module (docs/python.md): what editors complete and type checkers
# check. The implementation is the compiled _keybake extension.
import os
from typing import Any, Iterator, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
has_cuda: bool
schemes: list[str]

PathLike = Union[str, bytes, os.PathLike[str]]
Paths = Union[PathLike, Sequence[PathLike]]
# "A:B" (either side may be empty), a frame number, (A, B) with either side None, range(A, B)
FrameSelection = Union[None, str, int, tuple[Optional[int], Optional[int]], range]

class InputError(ValueError):
    """Bad input or usage (the CLI's exit 2); the message names the file or argument."""

class UnavailableError(RuntimeError):
    """A device or feature missing from this build or machine (the CLI's exit 3)."""

class Poses:
    """The keyframes of one bake: positions of every pose, one face list, optional colours
    and texture coordinates."""

    @staticmethod
    def from_arrays(
        positions: npt.ArrayLike,
        faces: Union[npt.ArrayLike, Sequence[Sequence[int]]],
        colors: Optional[npt.ArrayLike] = None,
        uvs: Optional[npt.ArrayLike] = None,
        corner_uvs: Optional[npt.ArrayLike] = None,
        names: Optional[Sequence[str]] = None,
        texture: str = "",
    ) -> Poses: ...
    @property
    def positions(self) -> npt.NDArray[np.float32]:
        """(poses, vertices, 3), read-only view."""
    @property
    def colors(self) -> Optional[npt.NDArray[np.float32]]:
        """(poses or 1, vertices, 4) RGBA, read-only view, or None."""
    @property
    def uvs(self) -> Optional[npt.NDArray[np.float32]]:
        """(vertices, 2), v up, read-only view, or None."""
    @property
    def faces(self) -> list[tuple[int, ...]]: ...
    @property
    def face_offsets(self) -> npt.NDArray[np.uint32]: ...
    @property
    def face_indices(self) -> npt.NDArray[np.uint32]: ...
    @property
    def count(self) -> int: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def texture(self) -> str: ...
    def __len__(self) -> int: ...

class FrameIterator(Iterator[tuple[int, float, npt.NDArray[np.float32]]]):
    def __iter__(self) -> FrameIterator: ...
    def __next__(self) -> tuple[int, float, npt.NDArray[np.float32]]: ...
    def __len__(self) -> int: ...

def read_poses(paths: Paths, ext: str = "", threads: Optional[int] = None) -> Poses: ...
def key_times(
    poses: Poses, duration: Optional[float] = None, times: Optional[Sequence[float]] = None
) -> list[float]: ...
def timeline(
    poses: Poses,
    fps: float = 30.0,
    duration: Optional[float] = None,
    times: Optional[Sequence[float]] = None,
    frames: FrameSelection = None,
) -> npt.NDArray[np.float64]: ...
def weights(scheme: str, key_times: Sequence[float], t: float) -> list[tuple[int, float]]: ...
def segment_times(scheme: str, key_times: Sequence[float]) -> list[float]: ...
def degree(scheme: str, keyframes: int) -> int: ...
def bake(
    poses: Poses,
    scheme: str = "bezier2",
    fps: float = 30.0,
    duration: Optional[float] = None,
    times: Optional[Sequence[float]] = None,
    frames: FrameSelection = None,
    device: str = "auto",
    threads: Optional[int] = None,
    cuda_block: int = 256,
) -> npt.NDArray[np.float32]: ...
def frames(
    poses: Poses,
    scheme: str = "bezier2",
    fps: float = 30.0,
    duration: Optional[float] = None,
    times: Optional[Sequence[float]] = None,
    frames: FrameSelection = None,
    device: str = "auto",
    threads: Optional[int] = None,
    cuda_block: int = 256,
) -> FrameIterator: ...
def write(
    poses: Union[Poses, Paths],
    output: PathLike,
    scheme: str = "bezier2",
    fps: float = 30.0,
    duration: Optional[float] = None,
    times: Optional[Sequence[float]] = None,
    frames: FrameSelection = None,
    time: Optional[float] = None,
    device: str = "auto",
    threads: Optional[int] = None,
    cuda_block: int = 256,
    gltf_curve: str = "sampled",
    sparse: str = "auto",
    up: str = "y",
    compress: bool = False,
    ascii: bool = False,
    texture: Optional[PathLike] = None,
    no_texture: bool = False,
    overwrite: bool = True,
    skip_existing: bool = False,
    clean: bool = False,
    dry_run: bool = False,
    quiet: bool = True,
    ext: str = "",
) -> dict[str, Any]: ...

has_render: bool

def render(poses: Union[Poses, Paths], output: Optional[PathLike] = None, **options: Any) -> dict[str, Any]:
    """keybake render POSES -o OUTPUT with each option the render flag of its name
    (width=640 is --width 640, camera_distance=3 is --camera-distance 3); returns the
    --json summary. Only when has_render (the renderer was built)."""
