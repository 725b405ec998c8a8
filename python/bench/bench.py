"""Speed of underarm driven from Python, measured in one run on this machine.

1. The cost per step of a controller written in Python over the built-in `pd` kind (the same
   300 s scene both ways).
2. The 300 s experiment (1 ms steps, PD on joint 1, free elbow) driven from Python through
   `underarm.run`, against a MuJoCo user's Python `mj_step` loop with the same controller on the
   same arm (Arai & Tachi's Table I), each recording every step in memory; then the same with
   the trace written to CSV. The ratio is underarm's time over MuJoCo's (aim: 0.5).

    pip install ./python mujoco && python python/bench/bench.py [--quick]

Each timing is the best of `--repeats` runs, alternated so that both see the same machine load.
"""

import argparse
import os
import tempfile
import time

import numpy as np

import underarm

KP, KD, SETPOINT = 60.0, 8.0, 1.0
# Table I's joint-1 friction (N m s/rad, N m) and a 12 N m actuator, written into both models
# rather than left to underarm's defaults.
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

# Arai & Tachi's Table I arm (underarm's default links) in MJCF: a horizontal plane (no
# gravity), the joint-1 friction and torque limit above, a free elbow, RK4 at 1 ms.
MJCF = f"""
<mujoco model="underarm-table1">
  <option timestep="0.001" integrator="RK4" gravity="0 0 0"/>
  <worldbody>
    <body name="link1">
      <joint name="j1" type="hinge" axis="0 0 1" damping="{VISCOUS}" frictionloss="{COULOMB}"/>
      <inertial pos="0.15 0 0" mass="1.0" diaginertia="0.24 0.24 0.4675"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.15 0 0" mass="1.0" diaginertia="0.004 0.004 0.0075"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="j1" ctrllimited="true" ctrlrange="-{TORQUE_LIMIT} {TORQUE_LIMIT}"/></actuator>
</mujoco>
"""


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


def mujoco_loop(mujoco, steps, out=None):
    """What a MuJoCo user writes: the controller in Python, mj_step, every step logged."""
    start = time.perf_counter()
    model = mujoco.MjModel.from_xml_string(MJCF)
    data = mujoco.MjData(model)
    data.qpos[1] = np.pi / 6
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
        print("MuJoCo is not installed (pip install mujoco): no comparison")
        return
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        for label, out_u, out_m in [
            ("in memory", None, None),
            ("trace written to CSV", os.path.join(tmp, "u"), os.path.join(tmp, "m.csv")),
        ]:
            u, m = [], []
            for _ in range(r):
                u.append(underarm_run(scene, out_u))
                m.append(mujoco_loop(mujoco, steps, out_m))
            rows.append((label, min(u), min(m)))
    print(f"against MuJoCo {mujoco.__version__}'s Python mj_step loop, the same PD in Python:")
    for label, u, m in rows:
        print(f"  {label:<22} underarm {u:6.3f} s   MuJoCo {m:6.3f} s   ratio {u / m:.2f}")


if __name__ == "__main__":
    main()
