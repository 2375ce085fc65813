# Type stub for the package kinema (the extension kinema._kinema). tests/python/test_stub.py
# keeps its names equal to the module's, and the keywords listed here equal the tables the
# extension takes them from (python/keywords.cpp), whose defaults are the library's.
import os
from typing import Callable, Iterator, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Frames = Union[None, str, Sequence[int]]
# A sound file, or one per clip, each a path or (path, offset in seconds).
AudioFile = Union[str, "os.PathLike[str]"]
Audio = Union[
    None, AudioFile, Tuple[AudioFile, float], Sequence[Union[AudioFile, Tuple[AudioFile, float]]]
]

class InputError(ValueError):
    subject: Optional[str]

class Clip:
    @property
    def fps(self) -> float: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def first_frame(self) -> int: ...
    @property
    def duration(self) -> float: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def parents(self) -> list[int]: ...
    @property
    def format(self) -> str: ...
    @property
    def name(self) -> str: ...
    @staticmethod
    def from_positions(
        array: npt.ArrayLike,
        parents: Optional[Sequence[int]] = None,
        chain: Optional[str] = None,
        *,
        names: Optional[Sequence[str]] = None,
        fps: float,
    ) -> Clip: ...
    def positions(self, frames: Frames = None) -> npt.NDArray[np.float64]: ...
    def warp(
        self, *, speed: Optional[float] = None, map: Optional[str] = None, fps: Optional[float] = None
    ) -> Clip: ...
    def save(self, path: str) -> None: ...

class FrameIterator:
    def __iter__(self) -> FrameIterator: ...
    def __next__(self) -> npt.NDArray[np.uint8]: ...
    def __len__(self) -> int: ...

class Renderer:
    def __init__(
        self,
        *,
        gl: str = "auto",
        size: Tuple[int, int] = ...,
        camera: str = ...,
        view: str = ...,
        azimuth: Optional[float] = None,
        elevation: Optional[float] = None,
        distance: Optional[float] = None,
        look_at: Optional[str] = None,
        fov: float = ...,
        ortho: bool = False,
        background: str = ...,
        bone_radius: Optional[float] = None,
        up: Optional[str] = None,
        trail: Union[None, str, Sequence[str]] = None,
        trail_seconds: float = ...,
        label: bool = False,
        transparent: bool = False,
        ground: bool = True,
    ) -> None: ...
    @property
    def options(self) -> dict: ...
    def render(self, clip: Clip, frames: Frames = None) -> npt.NDArray[np.uint8]: ...
    def render_frame(self, clip: Clip, frame: int) -> npt.NDArray[np.uint8]: ...
    def frames(self, clip: Clip, frames: Frames = None) -> FrameIterator: ...

def read(
    path: str,
    motion: Optional[str] = None,
    *,
    fps: Optional[float] = None,
    lenient: bool = False,
    bvh_translation: str = "auto",
    chain: Optional[str] = None,
    parents: Optional[Sequence[int]] = None,
    names: Optional[Sequence[str]] = None,
) -> Clip: ...
Clips = Union[Clip, Sequence[Clip]]

def render(
    clip: Clips,
    output: str,
    *,
    threads: int = ...,
    shard: Optional[str] = None,
    gl: str = "auto",
    progress: Optional[Callable[[int, int], object]] = None,
    size: Tuple[int, int] = ...,
    camera: str = ...,
    view: str = ...,
    azimuth: Optional[float] = None,
    elevation: Optional[float] = None,
    distance: Optional[float] = None,
    look_at: Optional[str] = None,
    fov: float = ...,
    ortho: bool = False,
    background: str = ...,
    bone_radius: Optional[float] = None,
    up: Optional[str] = None,
    trail: Union[None, str, Sequence[str]] = None,
    trail_seconds: float = ...,
    label: bool = False,
    transparent: bool = False,
    ground: bool = True,
    frames: Frames = None,
    number: str = ...,
    start_number: int = ...,
    png_level: Optional[int] = None,
    skip_existing: bool = False,
    fps_out: Optional[float] = None,
    crf: Optional[int] = None,
    preset: Optional[str] = None,
    audio: Audio = None,
    audio_channels: str = ...,
    speed: Optional[float] = None,
    map: Optional[str] = None,
    fps: Optional[float] = None,
    names: Optional[Sequence[str]] = None,
    layout: str = ...,
    columns: Optional[int] = None,
    offset: float = ...,
    align_end: bool = False,
) -> dict: ...
def still(
    clip: Clips,
    output: str,
    *,
    gl: str = "auto",
    style: str = ...,
    poses: Optional[int] = None,
    every: Optional[float] = None,
    frames: Frames = None,
    trail: Union[None, str, Sequence[str]] = None,
    names: Optional[Sequence[str]] = None,
    size: Tuple[int, int] = ...,
    view: str = ...,
    azimuth: Optional[float] = None,
    elevation: Optional[float] = None,
    background: str = ...,
    bone_radius: Optional[float] = None,
    up: Optional[str] = None,
    label: bool = False,
    ground: bool = True,
) -> None: ...
def align(
    reference: Clip,
    motion: Clip,
    *,
    joints: Union[None, str, Sequence[str]] = None,
    velocity_weight: float = ...,
    window: Optional[float] = None,
    open_end: bool = False,
    max_speed: float = ...,
    smoothing: float = ...,
) -> dict: ...
def strip(
    clip: Clip,
    output: str,
    *,
    gl: str = "auto",
    lenient: bool = False,
    progress: Optional[Callable[[int, int], object]] = None,
    speed: Optional[float] = None,
    map: Optional[str] = None,
    fps: Optional[float] = None,
    after: Union[None, str, Clip, Sequence[Union[str, Clip]]] = None,
    fps_after: Union[None, float, Sequence[float]] = None,
    names: Optional[Sequence[str]] = None,
    columns: int = ...,
    cell: Tuple[int, int] = ...,
    overlay: bool = False,
    camera: str = ...,
    fps_out: Optional[float] = None,
    azimuth: Optional[float] = None,
    elevation: Optional[float] = None,
    look_at: Optional[str] = None,
    background: str = ...,
) -> None: ...
def diff(
    a: str,
    b: str,
    *,
    fail: float = ...,
    failpercent: float = ...,
    hardfail: float = ...,
    warn: float = ...,
    warnpercent: float = ...,
    hardwarn: float = ...,
    output: Optional[str] = None,
    junit: Optional[str] = None,
    html: Optional[str] = None,
    allow_new: bool = False,
    update: bool = False,
    force: bool = False,
    verbose: bool = False,
    threads: int = ...,
) -> dict: ...
