"""underarm from Python: scenes, runs with a controller written in Python, step-by-step
simulation, the arm's model (`Model`: dynamics, energy, linearization), Gymnasium environments
(`import underarm.gym`) and sweeps, local or on Ray; and
`python -m underarm`, the command line with controllers written in Python (`kind = "python"`).

The simulation runs in Rust (the `underarm` crate); this package is a thin layer over it.
"""

import os
import sys


def _rust_module():
    """The Rust module: this package's own `underarm._underarm`, or a crate's build of it with
    controller kinds of its own, which an installed package names by an entry point in the group
    `underarm.module` (docs/python.md, "Your own Rust kinds"). It is then
    `underarm._underarm` for every module of the package (and for pickles)."""
    from importlib.metadata import entry_points

    found = sorted(entry_points(group="underarm.module"), key=lambda e: e.name)
    if not found:
        from . import _underarm

        return _underarm
    if len(found) > 1:
        names = ", ".join(f"{e.name} ({e.value})" for e in found)
        raise ImportError(
            f"several builds of underarm's module are installed ({names}): keep one "
            "(`pip uninstall` the others)"
        )
    module = found[0].load()
    sys.modules[__name__ + "._underarm"] = module
    return module


_underarm = _rust_module()
from ._underarm import Measurement, Model, Run, Scene, Sim, VecSim  # noqa: E402
from .errors import (
    Diverged,
    OutputError,
    PlanRefused,
    RefusalReason,
    SceneError,
    UnderarmError,
)

__all__ = [
    "Diverged",
    "Measurement",
    "Model",
    "OutputError",
    "PlanRefused",
    "RefusalReason",
    "Run",
    "Scene",
    "SceneError",
    "Sim",
    "UnderarmError",
    "VecSim",
    "run",
    "sweep",
]


def _scene(scene):
    """A `Scene`, or a scene file's path, as a `Scene`."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike)):
        return Scene.load(scene)
    raise TypeError(f"expected an underarm.Scene or a scene file's path, got {type(scene).__name__}")


def run(scene, controller=None, out=None, raise_on_diverge=True):
    """Runs `scene` to its end and returns a `Run` (`.trace`, `.summary`, `.write(dir)`).

    `scene` is a `Scene` or a scene file's path (a scene without a `[controller]` table needs
    `controller`). `controller` is a callable `controller(m) -> (torque, brake)` (or `(torque,
    brake, torque2)`) or an object with `step(m)` (and, optionally, `reset()`, called once
    before the run); without one the scene's own `[controller]` runs (`kind = "python"`
    included). `m` is a `Measurement` (`t`, `step`, `phi`, `psi`, `phi_dot`, `psi_dot`: the
    sensors' readings), `torque` is joint 1's motor torque and `torque2` joint 2's (default 0),
    numbers in N m (the actuator clips them; an undriven joint ignores its own), and `brake` is
    `"engage"` or `"release"` (or True/False); any other answer is a `TypeError` or
    `ValueError` naming the step.

    An exception the controller raises (Ctrl-C's `KeyboardInterrupt` included, which stops a
    built-in controller's run too, within 64 control periods) stops the run and comes back as
    itself, with a `step` attribute; nothing is written then. `out`, when given, is a folder
    that gets what `underarm run` writes. A run that diverges (a NaN or infinite torque, a
    runaway plant) is written to `out` as the command writes it, then raised as `Diverged`, the
    partial `Run` as its `run`; with `raise_on_diverge=False` the `Run` is returned, and
    `run.summary["diverged"]` says why.
    """
    step = None
    if controller is not None:
        step = getattr(controller, "step", None)
        if callable(step):
            reset = getattr(controller, "reset", None)
            if callable(reset):
                reset()
        elif callable(controller):
            step = controller
        else:
            raise TypeError("expected a controller(m) callable or an object with step(m)")
    return _underarm.run(
        _scene(scene), step, None if out is None else os.fspath(out), raise_on_diverge
    )


from .sweep import Sweep, sweep  # noqa: E402 (needs `_scene`)
