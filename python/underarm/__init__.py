"""underarm from Python: scenes, runs with a controller written in Python, step-by-step
simulation, Gymnasium environments (`import underarm.gym`) and sweeps, local or on Ray.

The simulation runs in Rust (the `underarm` crate); this package is a thin layer over it.
"""

import os

from . import _underarm
from ._underarm import Run, Scene
from .errors import OutputError, PlanRefused, SceneError, UnderarmError

__all__ = [
    "OutputError",
    "PlanRefused",
    "Run",
    "Scene",
    "SceneError",
    "UnderarmError",
    "run",
]


def _scene(scene):
    """A `Scene`, or a scene file's path, as a `Scene`."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike)):
        return Scene.load(scene)
    raise TypeError(f"expected an underarm.Scene or a scene file's path, got {type(scene).__name__}")


def run(scene, controller=None, out=None):
    """Runs `scene` to its end and returns a `Run` (`.trace`, `.summary`, `.write(dir)`).

    `scene` is a `Scene` or a scene file's path. Without `controller`, the scene's own
    `[controller]` runs. `out`, when given, is a folder that gets what `underarm run` writes.
    """
    return _underarm.run(_scene(scene), out=None if out is None else os.fspath(out))
