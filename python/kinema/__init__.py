"""kinema from Python: motion capture clips (ASF+AMC, BVH) read, their joint positions,
warps and alignments, frames rendered into NumPy arrays, and the files `kinema render`,
`kinema still`, `kinema strip` and `kinema diff` write, through the same library jobs.

    import kinema
    clip = kinema.read("walk.bvh")
    xyz = clip.positions()                      # (frames, joints, 3) float64
    frame = kinema.Renderer(size=(320, 240)).render_frame(clip, clip.first_frame)
    kinema.render(clip, "walk.mp4")
    kinema.render([truth, predicted], "compare.mp4", layout="side", label=True)
    kinema.still(clip, "figure.png", style="filmstrip")

Rendering runs on one thread of the process, which holds its one OpenGL context; calls
from any number of threads are safe and are served one at a time, with the GIL released.
Errors in the input raise kinema.InputError (a ValueError) with kinema's words.
"""

from ._kinema import (
    Clip,
    FrameIterator,
    InputError,
    Renderer,
    align,
    diff,
    read,
    render,
    still,
    strip,
)

__all__ = [
    "Clip",
    "FrameIterator",
    "InputError",
    "Renderer",
    "align",
    "diff",
    "read",
    "render",
    "still",
    "strip",
]
