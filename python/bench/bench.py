"""Speed of underarm driven from Python, measured in one run on this machine.

1. The cost per step of a controller written in Python over the built-in `pd` kind (the same
   300 s scene both ways).
2. The 300 s experiment (1 ms steps, PD on joint 1, free elbow) driven from Python through
   `underarm.run`, against a MuJoCo user's Python `mj_step` loop with the same controller on the
   same arm (Arai & Tachi's Table I), each recording every step in memory; then the same with
   the trace written to CSV. The ratio is underarm's time over MuJoCo's (aim: 0.5). MuJoCo's
   model is the scene's arm as `scripts/mujoco_arm.py` writes it for `underarm bench`.

    scripts/mujoco-venv                                   # target/mujoco-venv, with MuJoCo
    target/mujoco-venv/bin/pip install ./python
    target/mujoco-venv/bin/python python/bench/bench.py [--quick]

Each timing is the best of `--repeats` runs, alternated so that both see the same machine load.
"""

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import underarm

KP, KD, SETPOINT = 60.0, 8.0, 1.0
# Table I's joint-1 friction (N m s/rad, N m) and a 12 N m actuator, written into the scene
# rather than left to underarm's defaults (MuJoCo's model is written from the scene).
VISCOUS, COULOMB, TORQUE_LIMIT = 2.2, 4.3, 12.0

SCENE = f"""
name = "bench-pd-free-elbow"
duration = {{duration}}
[arm.joint1]
viscous = {VISCOUS}
coulomb = {COULOMB}
[actuator]
torque_limit = {TORQUE_LIMIT}
[initial]
psi = "pi/6"
[output]
plots = false
[controller]
kind = "pd"
setpoint = {SETPOINT}
kp = {KP}
kd = {KD}
"""

# The MJCF is written from the scene by the writer `underarm bench` runs MuJoCo with, so that
# the two models cannot disagree.
SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"


def mjcf(scene, timestep, integrator):
    """The scene's arm in MJCF, as `scripts/mujoco_arm.py` writes it: its links, joint-1 rotor
    inertia, both joints' friction, gravity and the motor's torque limit, `integrator` at steps
    of `timestep` s."""
    sys.path.insert(0, str(SCRIPTS))
    import mujoco_arm

    def link(i):
        return {k: scene.get(f"arm.link{i}.{k}") for k in ("length", "mass", "com", "inertia")}

    arm = {
        "link1": link(1),
        "link2": link(2),
        "rotor_inertia": scene.get("arm.joint1.rotor_inertia"),
        "friction": [
            [scene.get(f"arm.joint{j}.viscous"), scene.get(f"arm.joint{j}.coulomb")]
            for j in (1, 2)
        ],
        "gravity": scene.get("plant.gravity"),
        "down": scene.get("plant.down"),
        "torque_limit": scene.get("actuator.torque_limit"),
    }
    return mujoco_arm.mjcf(arm, timestep, integrator)


def pd(m):
    return KP * (SETPOINT - m.phi) - KD * m.phi_dot, "release"


def underarm_run(scene, out=None):
    start = time.perf_counter()
    run = underarm.run(scene, controller=pd, out=out)
    trace = run.trace
    elapsed = time.perf_counter() - start
    assert len(trace["t"]) == scene.steps
    return elapsed


def underarm_builtin(scene):
    start = time.perf_counter()
    trace = underarm.run(scene).trace
    elapsed = time.perf_counter() - start
    assert len(trace["t"]) == scene.steps
    return elapsed


def mujoco_loop(mujoco, xml, initial, steps, out=None):
    """What a MuJoCo user writes: the controller in Python, mj_step, every step logged."""
    start = time.perf_counter()
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = initial
    log = np.empty((steps, 6))
    for k in range(steps):
        phi, phi_dot = data.qpos[0], data.qvel[0]
        tau = KP * (SETPOINT - phi) - KD * phi_dot
        data.ctrl[0] = tau
        log[k] = (data.time, phi, data.qpos[1], phi_dot, data.qvel[1], tau)
        mujoco.mj_step(model, data)
    if out is not None:
        np.savetxt(out, log, delimiter=",", header="t,phi,psi,phi_dot,psi_dot,tau", comments="")
    return time.perf_counter() - start


def best(f, repeats):
    return min(f() for _ in range(repeats))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="30 s runs instead of 300 s")
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    duration = 30.0 if args.quick else 300.0
    scene = underarm.Scene.from_toml(SCENE.format(duration=duration))
    steps = scene.steps
    r = args.repeats

    builtin = best(lambda: underarm_builtin(scene), r)
    python = best(lambda: underarm_run(scene), r)
    print(f"{duration:.0f} s PD run, free elbow, 1 ms ({steps} steps), trace kept in memory:")
    print(f"  built-in pd kind           {builtin:7.3f} s  ({1e6 * builtin / steps:.2f} us/step)")
    print(f"  Python controller          {python:7.3f} s  ({1e6 * python / steps:.2f} us/step)")
    print(f"  cost of the Python call    {1e6 * (python - builtin) / steps:7.2f} us/step")

    try:
        import mujoco
    except ImportError:
        print("MuJoCo is not installed (scripts/mujoco-venv makes a venv with it): no comparison")
        return
    xml = mjcf(scene, scene.get("control_period"), "RK4")
    initial = [scene.get("initial.phi"), scene.get("initial.psi")]
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        for label, out_u, out_m in [
            ("in memory", None, None),
            ("trace written to CSV", os.path.join(tmp, "u"), os.path.join(tmp, "m.csv")),
        ]:
            u, m = [], []
            for _ in range(r):
                u.append(underarm_run(scene, out_u))
                m.append(mujoco_loop(mujoco, xml, initial, steps, out_m))
            rows.append((label, min(u), min(m)))
    print(f"against MuJoCo {mujoco.__version__}'s Python mj_step loop, the same PD in Python:")
    for label, u, m in rows:
        print(f"  {label:<22} underarm {u:6.3f} s   MuJoCo {m:6.3f} s   ratio {u / m:.2f}")


if __name__ == "__main__":
    main()
