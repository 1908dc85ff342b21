"""raypack: a SIMD ray/sphere kernel for numpy arrays.

Scenes of spheres and distant lights are traced on every core with the GIL
released; rays come in as (M, 3) arrays and hits go out as numpy arrays. See
docs/python.md in the repository.
"""
from ._raypack import (
    Camera,
    NotCommittedError,
    Scene,
    UnsupportedIsaError,
    __version__,
    best_isa,
    isa_supported,
)
from .images import to_srgb8, write_png
from .scenes import default_scene

__all__ = [
    "Camera",
    "NotCommittedError",
    "Scene",
    "UnsupportedIsaError",
    "__version__",
    "best_isa",
    "default_scene",
    "isa_supported",
    "to_srgb8",
    "write_png",
]
