"""A step loop written in Python, underarm's `Sim` against MuJoCo's `mj_step`, at equal accuracy,
measured in one run on this machine.

The run: bench.py's PD on joint 1 (Table I's arm, joint-1 viscous friction 2.2 N m s/rad with
Table I's Coulomb 4.3 N m and without, a 12 N m limit, the elbow free from psi = pi/6), the
controller in Python once per 1 ms control period on the true state, the torque held over the
period. Each engine's max |psi error| over the run is taken against
the exact reference, underarm's analytic plant (RK4 with exact stick/slip) at 64 substeps
(its own error: the difference from 16 substeps, printed). underarm runs Rapier at 1 substep
with 1, 2, 4 (its default) and 8 solver iterations (Rapier's multibody takes each iteration as
a substep: its error is first order in the control period over iterations x substeps) and the
analytic plant at 1 substep; MuJoCo runs each of Euler, implicitfast and RK4 at 1, 0.5, 0.25
and 0.125 ms (a control period of several steps holds the torque). For each underarm setting
the MuJoCo setting compared is the cheapest whose error is at most 1.25 times underarm's: equal
accuracy. The ratio is underarm's time over that setting's (aim: 0.5); each loop keeps every
period's state (underarm in its trace, read at the end; MuJoCo in a numpy array). MuJoCo's
model is the scene's arm as `scripts/mujoco_arm.py` writes it for `underarm bench` (bench.py's
`mjcf`), started from the scene's initial angles. The load average is printed at the start and
the end.

    scripts/mujoco-venv                                   # target/mujoco-venv, with MuJoCo
    target/mujoco-venv/bin/pip install ./python
    target/mujoco-venv/bin/python python/bench/python_loop.py [--duration 30] [--repeats 3]

A time is the CPU time of the loop's thread (`time.thread_time`: on a loaded machine the wall
time is mostly other processes' turns). Every setting of both engines is timed once a round,
`--repeats` rounds: each time is its setting's best round, so that both engines see the same
load, and MuJoCo's cheapest setting at an accuracy is picked by those best times.
"""

import argparse
import os
import time

import numpy as np

import underarm
from bench import mjcf

KP, KD, SETPOINT = 60.0, 8.0, 1.0
VISCOUS, TORQUE_LIMIT = 2.2, 12.0
PERIOD = 1e-3
# Joint 1's Coulomb friction, N m: Table I's, and none (MuJoCo's `frictionloss` is a soft
# constraint that no step size brings to the exact stick/slip: without it both engines converge).
COULOMBS = [4.3, 0.0]

SCENE = f"""
name = "bench-python-loop"
duration = {{duration}}
[arm.joint1]
viscous = {VISCOUS}
coulomb = {{coulomb}}
[actuator]
torque_limit = {TORQUE_LIMIT}
[initial]
psi = "pi/6"
[plant]
engine = "{{engine}}"
substeps = {{substeps}}
solver_iterations = {{iterations}}
"""


def scene(duration, coulomb, engine="rapier", substeps=1, iterations=4):
    text = SCENE.format(
        duration=duration, coulomb=coulomb, engine=engine, substeps=substeps, iterations=iterations
    )
    return underarm.Scene.from_toml(text)


def underarm_loop(s):
    """What a user writes with `Sim`: read the state, command, step; the trace at the end."""
    start = time.thread_time()
    sim = underarm.Sim(s)
    sim.reset()
    for _ in range(s.steps):
        phi, _, phi_dot, _ = sim.state
        sim.apply(KP * (SETPOINT - phi) - KD * phi_dot, "release")
    psi = sim.trace()["psi"]
    return time.thread_time() - start, np.append(psi, sim.state[1])


def mujoco_loop(mujoco, s, integrator, timestep):
    """What a MuJoCo user writes: the state, the controller, mj_step for the period, logged."""
    xml = mjcf(s, timestep, integrator)
    start = time.thread_time()
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = [s.get("initial.phi"), s.get("initial.psi")]
    per_period = round(PERIOD / timestep)
    steps = s.steps
    log = np.empty((steps + 1, 4))
    for k in range(steps):
        phi, phi_dot = data.qpos[0], data.qvel[0]
        log[k] = (phi, data.qpos[1], phi_dot, data.qvel[1])
        data.ctrl[0] = KP * (SETPOINT - phi) - KD * phi_dot
        mujoco.mj_step(model, data, nstep=per_period)
    log[steps] = (data.qpos[0], data.qpos[1], data.qvel[0], data.qvel[1])
    return time.thread_time() - start, log[:, 1]


# (label, engine, solver iterations), each at 1 substep; the analytic plant has no iterations.
UNDERARM = [
    ("Rapier, 1 iteration, 1 substep", "rapier", 1),
    ("Rapier, 2 iterations, 1 substep", "rapier", 2),
    ("Rapier, 4 iterations, 1 substep (default)", "rapier", 4),
    ("Rapier, 8 iterations, 1 substep", "rapier", 8),
    ("analytic, 1 substep", "analytic", 4),
]
# Errors within this factor count as equal (MuJoCo's RK4 at 1 ms and the analytic plant, both RK4
# at 1 ms on the same equations, differ in the last digits).
SAME = 1.25
MUJOCO = [(i, h) for i in ["Euler", "implicitfast", "RK4"] for h in [1e-3, 5e-4, 2.5e-4, 1.25e-4]]


def case(mujoco, duration, coulomb, repeats):
    base = scene(duration, coulomb)
    steps = base.steps
    _, reference = underarm_loop(scene(duration, coulomb, "analytic", 64))
    _, coarser = underarm_loop(scene(duration, coulomb, "analytic", 16))
    print(f"joint-1 Coulomb friction {coulomb} N m; reference: analytic, 64 substeps (against 16:"
          f" {np.max(np.abs(coarser - reference)):.1e} rad)")
    ours = [(label, scene(duration, coulomb, engine, iterations=iterations))
            for label, engine, iterations in UNDERARM]
    # Every setting of both engines timed once a round, the rounds repeated: each setting's
    # time is its best round, and its error (the same every round) is the first round's.
    times = {}
    errors = {}
    for _ in range(repeats):
        for label, s in ours:
            t, psi = underarm_loop(s)
            times.setdefault(label, []).append(t)
            errors.setdefault(label, np.max(np.abs(psi - reference)))
        for setting in MUJOCO:
            t, psi = mujoco_loop(mujoco, base, *setting)
            times.setdefault(setting, []).append(t)
            errors.setdefault(setting, np.max(np.abs(psi - reference)))
    best = {k: min(v) for k, v in times.items()}
    for label, _ in ours:
        print(f"  underarm {label:<42} max |psi error| {errors[label]:.2e} rad"
              f"  {1e6 * best[label] / steps:6.2f} us/period")
    for setting in MUJOCO:
        integrator, h = setting
        print(f"  MuJoCo {integrator:<12} {1e3 * h:5.3f} ms{'':<26} max |psi error|"
              f" {errors[setting]:.2e} rad  {1e6 * best[setting] / steps:6.2f} us/period")
    for label, _ in ours:
        error = errors[label]
        equal = [m for m in MUJOCO if errors[m] <= SAME * error]
        if not equal:
            print(f"  {label}: no MuJoCo setting reaches its {error:.1e} rad: no ratio")
            continue
        cheapest = min(equal, key=best.get)
        integrator, h = cheapest
        u, m = best[label], best[cheapest]
        print(f"  equal accuracy: underarm {label} ({error:.1e} rad) {1e6 * u / steps:.2f} us/period,"
              f" MuJoCo {integrator} {1e3 * h:g} ms ({errors[cheapest]:.1e} rad)"
              f" {1e6 * m / steps:.2f} us/period: ratio {u / m:.2f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=30.0, help="s of the run (default: 30)")
    p.add_argument("--repeats", type=int, default=3, help="timings a side (default: 3)")
    args = p.parse_args()
    import mujoco

    print(f"{args.duration:.0f} s PD run, free elbow, 1 ms control period, the step loop in Python;"
          f" MuJoCo {mujoco.__version__}, best of {args.repeats}; load average {load()}")
    for coulomb in COULOMBS:
        case(mujoco, args.duration, coulomb, args.repeats)
    print(f"load average {load()}")


def load():
    """The 1, 5 and 15 minute load averages, for the record of what the timings shared."""
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


if __name__ == "__main__":
    main()
