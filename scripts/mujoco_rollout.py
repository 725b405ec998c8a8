"""MuJoCo's C rollout on the work `underarm bench` times: the Table I arm (free elbow, no
friction, no gravity in the plane), `runs` open-loop runs of `steps` 1 ms steps of
tau = 0.5 sin(2 pi 1.5 t), on `threads` threads, with the Euler and RK4 integrators.
Prints one JSON object: the version, and for each integrator the best of `repeats` wall times
(`euler_s`, `rk4_s`) and run 0's psi after every step (`euler_psi`, `rk4_psi`). Run by
`underarm bench` (see `scripts/mujoco-venv` for a Python that has MuJoCo)."""
import json
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

runs, steps, threads, repeats = (int(a) for a in sys.argv[1:5])

ARM = """
<mujoco>
  <option timestep="0.001" gravity="0 0 0" integrator="{integrator}"/>
  <worldbody>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.15 0 0" mass="1" diaginertia="0.4675 0.4675 0.4675"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="joint2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.15 0 0" mass="1" diaginertia="0.0075 0.0075 0.0075"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="joint1"/></actuator>
</mujoco>
"""

t = np.arange(steps) * 1e-3
control = np.tile((0.5 * np.sin(2 * np.pi * 1.5 * t))[None, :, None], (runs, 1, 1))
out = {"version": mujoco.__version__}
for integrator in ["Euler", "RK4"]:
    model = mujoco.MjModel.from_xml_string(ARM.format(integrator=integrator))
    datas = [mujoco.MjData(model) for _ in range(threads)]
    data = datas[0]
    data.qpos[:] = [0.0, 0.3]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    initial = np.tile(state0, (runs, 1))
    best = float("inf")
    with rollout.Rollout(nthread=threads) as r:
        for _ in range(repeats):
            start = time.perf_counter()
            state, _ = r.rollout(model, datas, initial, control)
            best = min(best, time.perf_counter() - start)
    out[integrator.lower() + "_s"] = best
    # The full-physics state is (time, qpos, qvel, ...): psi is qpos[1].
    out[integrator.lower() + "_psi"] = state[0, :, 2].tolist()
print(json.dumps(out))
