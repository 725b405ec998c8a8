"""MuJoCo's side of `underarm bench` on an arm of the scene's values: the MJCF made here from
them (read with everything else from the JSON file named by the first argument, so the two
cannot drift), and one of three jobs (`job`):

- "swing": the pendubot swing-up in a Python loop, RK4 at the scene's control period, the same
  controller (the feedforward and time-varying LQR gains underarm computed, then its LQR at the
  top) applied every step from the exact state, every step logged (time, angles, rates, torque)
  and written as CSV. Keys: the arm's (below), dt, steps, torque_limit, initial ([phi, psi,
  phi', psi']), track (rows [phi_ref, psi_ref, phi'_ref, psi'_ref, tau_ref, K1..K4, k]: u = tau
  + K (x - x_ref) + k, one a step while tracking), hold ({goal, u, k}: u = u_goal - K (x -
  goal)), repeats, mjcf (where to write the model), log (where to write the CSV). Prints the
  version, `loop_s` (the loop alone) and `total_s` (the loop and the CSV written), each the best
  of `repeats`, and phi, psi after every step of the last repeat.
- "sine": the free elbow under the open-loop sine `amplitude sin(2 pi frequency_hz t)` at joint
  1 for `steps` steps of `dt` from `initial`, in a Python loop as a MuJoCo user writes it, every
  step logged and the CSV written to `log`, once with each of `integrators`. Prints `seconds`
  (the loop and the CSV, best of `repeats`, per integrator).
- "work_precision": for each case (the arm's keys, initial, hold: the torque's hold in s,
  torque: one value a hold) and each setting (integrator, n: steps a hold), MuJoCo's C rollout
  on one thread: psi at the end of every hold, and the cost per simulated second in CPU time
  (the best of `batches` rollouts of enough copies to take `min_cpu` s, in one call each).

The arm's keys: link1/link2 ({length, mass, com, inertia about the COM}), rotor_inertia,
friction ([[viscous, coulomb]] per joint), gravity, down, torque_limit. Run by `underarm bench`
(see `scripts/mujoco-venv` for a Python that has MuJoCo), and its `mjcf` by
`python/bench/bench.py` and, through it, `python/bench/python_loop.py`."""
import json
import math
import sys
import time

import mujoco

ARM = """<mujoco model="pendubot">
  <!-- Written by scripts/mujoco_arm.py from the scene's values. -->
  <option timestep="{dt!r}" integrator="{integrator}" gravity="{gx!r} 0 {gz!r}">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="0 1 0" armature="{armature!r}"
             damping="{damping1!r}" frictionloss="{frictionloss1!r}"/>
      <inertial pos="0 0 {c1!r}" mass="{m1!r}" diaginertia="{i1!r} {i1!r} {i1!r}"/>
      <body name="link2" pos="0 0 {l1!r}">
        <joint name="joint2" type="hinge" axis="0 1 0"
               damping="{damping2!r}" frictionloss="{frictionloss2!r}"/>
        <inertial pos="0 0 {c2!r}" mass="{m2!r}" diaginertia="{i2!r} {i2!r} {i2!r}"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="joint1" ctrllimited="true" ctrlrange="-{limit!r} {limit!r}"/>
  </actuator>
</mujoco>
"""


def mjcf(s, dt, integrator):
    """The arm of `s` at the step `dt` with `integrator`: it hangs along -z at zero angles, the
    joints turn about +y; gravity pulls at the angle `down` from the arm's zero direction,
    measured as the joints turn."""
    l1, l2 = s["link1"], s["link2"]
    (v1, c1), (v2, c2) = s["friction"]
    g, down = s["gravity"], s["down"]
    return ARM.format(
        dt=dt,
        integrator=integrator,
        gx=-g * math.sin(down),
        gz=-g * math.cos(down),
        armature=s["rotor_inertia"],
        damping1=v1,
        frictionloss1=c1,
        damping2=v2,
        frictionloss2=c2,
        c1=-l1["com"],
        m1=l1["mass"],
        i1=l1["inertia"],
        l1=-l1["length"],
        c2=-l2["com"],
        m2=l2["mass"],
        i2=l2["inertia"],
        limit=s["torque_limit"],
    )


def wrap(a):
    """As underarm wraps an angle error into [-pi, pi]."""
    return a - 2 * math.pi * round(a / (2 * math.pi))


def swing(model, data, s):
    """One run of the controller from the initial state: the log's rows."""
    mujoco.mj_resetData(model, data)
    data.qpos[:] = s["initial"][:2]
    data.qvel[:] = s["initial"][2:]
    mujoco.mj_forward(model, data)
    track, hold = s["track"], s["hold"]
    g1, g2, g3, g4 = hold["goal"]
    ug = hold["u"]
    h1, h2, h3, h4 = hold["k"]
    dt, limit = s["dt"], s["torque_limit"]
    qpos, qvel, ctrl = data.qpos, data.qvel, data.ctrl
    log = []
    for k in range(s["steps"]):
        p1, p2 = qpos[0], qpos[1]
        v1, v2 = qvel[0], qvel[1]
        if k < len(track):
            r1, r2, r3, r4, tau, k1, k2, k3, k4, k0 = track[k]
            u = tau + k1 * wrap(p1 - r1) + k2 * wrap(p2 - r2) + k3 * (v1 - r3) + k4 * (v2 - r4) + k0
        else:
            u = ug - (h1 * wrap(p1 - g1) + h2 * wrap(p2 - g2) + h3 * (v1 - g3) + h4 * (v2 - g4))
        u = min(max(u, -limit), limit)
        ctrl[0] = u
        mujoco.mj_step(model, data)
        log.append((k * dt, p1, p2, v1, v2, u))
    return log


def write(path, log):
    with open(path, "w") as f:
        f.write("time,phi,psi,phi_dot,psi_dot,tau1\n")
        f.write("".join("%r,%r,%r,%r,%r,%r\n" % row for row in log))


def swing_job(s):
    xml = mjcf(s, s["dt"], "RK4")
    with open(s["mjcf"], "w") as f:
        f.write(xml)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    best_loop = best_total = float("inf")
    for _ in range(s["repeats"]):
        start = time.perf_counter()
        log = swing(model, data, s)
        loop = time.perf_counter() - start
        write(s["log"], log)
        best_loop = min(best_loop, loop)
        best_total = min(best_total, time.perf_counter() - start)
    # The state after each step: the next row's, and the final one.
    after = log[1:] + [(0.0, data.qpos[0], data.qpos[1])]
    return {
        "version": mujoco.__version__,
        "loop_s": best_loop,
        "total_s": best_total,
        "phi": [r[1] for r in after],
        "psi": [r[2] for r in after],
    }


def sine_job(s):
    dt, steps, limit = s["dt"], s["steps"], s["torque_limit"]
    amplitude, w = s["amplitude"], 2 * math.pi * s["frequency_hz"]
    seconds = {}
    for integrator in s["integrators"]:
        model = mujoco.MjModel.from_xml_string(mjcf(s, dt, integrator))
        data = mujoco.MjData(model)
        best = float("inf")
        for _ in range(s["repeats"]):
            start = time.perf_counter()
            mujoco.mj_resetData(model, data)
            data.qpos[:] = s["initial"][:2]
            data.qvel[:] = s["initial"][2:]
            qpos, qvel, ctrl = data.qpos, data.qvel, data.ctrl
            log = []
            for k in range(steps):
                u = min(max(amplitude * math.sin(w * k * dt), -limit), limit)
                ctrl[0] = u
                log.append((k * dt, qpos[0], qpos[1], qvel[0], qvel[1], u))
                mujoco.mj_step(model, data)
            write(s["log"], log)
            best = min(best, time.perf_counter() - start)
        seconds[integrator] = best
    return {"version": mujoco.__version__, "seconds": seconds}


def work_precision_job(s):
    import numpy as np
    from mujoco import rollout

    out = {"version": mujoco.__version__, "cases": []}
    for case in s["cases"]:
        results = []
        for setting in s["settings"]:
            n = setting["n"]
            model = mujoco.MjModel.from_xml_string(
                mjcf(case, case["hold"] / n, setting["integrator"])
            )
            data = mujoco.MjData(model)
            data.qpos[:] = case["initial"][:2]
            data.qvel[:] = case["initial"][2:]
            spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
            state0 = np.empty(mujoco.mj_stateSize(model, spec))
            mujoco.mj_getState(model, data, state0, spec)
            control = np.repeat(np.asarray(case["torque"], dtype=float), n)[None, :, None]
            # The full-physics state is (time, qpos, qvel, ...): psi is qpos[1].
            state, _ = rollout.rollout(model, data, state0[None, :], control)
            psi = state[0, n - 1 :: n, 2]
            start = time.process_time()
            rollout.rollout(model, data, state0[None, :], control)
            once = time.process_time() - start
            copies = max(1, min(1000, math.ceil(s["min_cpu"] / max(once, 1e-9))))
            initial = np.tile(state0, (copies, 1))
            controls = np.tile(control, (copies, 1, 1))
            best = float("inf")
            for _ in range(s["batches"]):
                start = time.process_time()
                rollout.rollout(model, data, initial, controls)
                best = min(best, time.process_time() - start)
            seconds = case["hold"] * len(case["torque"])
            results.append({"psi": psi.tolist(), "cost": best / (copies * seconds)})
        out["cases"].append(results)
    return out


def main():
    with open(sys.argv[1]) as f:
        s = json.load(f)
    job = {"swing": swing_job, "sine": sine_job, "work_precision": work_precision_job}[s["job"]]
    print(json.dumps(job(s)))


if __name__ == "__main__":
    main()
