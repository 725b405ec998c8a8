"""Gymnasium environments of the underarm arm. Importing this module registers:

- ``underarm/Arm-v0``: the joint-1 torque is the action;
- ``underarm/ArmBrake-v0``: the same, with the joint-2 brake as a second action.

``gymnasium.make("underarm/Arm-v0", scene=...)`` takes a scene file's path or an
`underarm.Scene`. The agent is the controller: the scene's `[controller]` is not used, everything
else (arm, sensors, brake, actuator, duration) is.

- Action: ``[a]``, ``a`` in [-1, 1]: the joint-1 torque as a fraction of the actuator's limit
  (`actuator.torque_limit`). With the brake: ``[a, b]``, and ``b > 0`` engages it.
- Observation: ``[phi, psi, phi_dot, psi_dot, phi_target, psi_target]``: the sensors' readings,
  exactly what a built-in controller sees (rad, rad/s), then the target (rad; ``target=``,
  default ``(0, 0)``, or ``reset(options={"target": ...})``).
- Reward: ``-((phi - phi_target)^2 + (psi - psi_target)^2) - 0.01 a^2`` on the true state after
  the step (`default_reward`); ``reward=callable(env, action) -> float`` replaces it and may read
  ``env.state``, ``env.target`` and ``env.measurement``.
- Termination: the plant diverged. Truncation: at the scene's duration.
- ``reset`` draws the sensors' noise seed and, with ``initial_noise`` (rad), a uniform
  perturbation of the initial angles from the env's generator: a seeded reset is
  deterministic.

`ArmVectorEnv` (``gymnasium.make_vec("underarm/Arm-v0", num_envs=N, vectorization_mode=
"vector_entry_point")``) steps N arms per call in Rust (`underarm.VecSim`).
"""

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import Diverged, Sim, VecSim, _scene

__all__ = ["ArmEnv", "ArmVectorEnv", "default_reward"]

_LOW = np.full(6, -np.inf)
_HIGH = np.full(6, np.inf)


def default_reward(env, action):
    """``-((phi - phi_target)^2 + (psi - psi_target)^2) - 0.01 a^2`` on the true state."""
    phi, psi, _, _ = env.state
    phi_t, psi_t = env.target
    return -((phi - phi_t) ** 2 + (psi - psi_t) ** 2) - 0.01 * float(action[0]) ** 2


def _action_space(brake):
    return spaces.Box(-1.0, 1.0, shape=(2 if brake else 1,), dtype=np.float32)


def _initial(sim, rng, noise):
    """The scene's initial state with the angles perturbed uniformly by up to `noise` rad."""
    phi, psi, phi_dot, psi_dot = sim.initial
    if noise:
        phi, psi = phi + rng.uniform(-noise, noise), psi + rng.uniform(-noise, noise)
    return (phi, psi, phi_dot, psi_dot)


class ArmEnv(gymnasium.Env):
    """One arm; see the module's documentation."""

    metadata = {"render_modes": []}

    def __init__(self, scene, target=(0.0, 0.0), brake=False, reward=None, initial_noise=0.0):
        self.sim = Sim(_scene(scene))
        self.brake = brake
        self.target = tuple(float(x) for x in target)
        self.reward_fn = reward or default_reward
        self.initial_noise = float(initial_noise)
        self.torque_limit = self.sim.scene.torque_limit
        self.action_space = _action_space(brake)
        self.observation_space = spaces.Box(_LOW, _HIGH, dtype=np.float64)
        self.measurement = None

    @property
    def state(self):
        """The true state (phi, psi, phi_dot, psi_dot)."""
        return self.sim.state

    def _obs(self):
        m = self.measurement
        return np.array([m.phi, m.psi, m.phi_dot, m.psi_dot, *self.target])

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options and "target" in options:
            self.target = tuple(float(x) for x in options["target"])
        sensor_seed = int(self.np_random.integers(2**62))
        state = _initial(self.sim, self.np_random, self.initial_noise)
        self.measurement = self.sim.reset(state, seed=sensor_seed)
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        torque = float(np.clip(a[0], -1.0, 1.0)) * self.torque_limit
        brake = "engage" if self.brake and a[1] > 0 else "release"
        terminated = False
        try:
            self.measurement = self.sim.step(torque, brake)
        except Diverged:
            terminated = True
        reward = float(self.reward_fn(self, a))
        return self._obs(), reward, terminated, self.sim.done and not terminated, {"t": self.sim.t}


class ArmVectorEnv(VectorEnv):
    """`num_envs` arms of one scene, stepped together in Rust; autoreset on the next step."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs, scene, target=(0.0, 0.0), brake=False, initial_noise=0.0):
        self.sims = VecSim(_scene(scene), num_envs)
        self.num_envs = num_envs
        self.brake = brake
        self.target = np.tile(np.asarray(target, dtype=np.float64), (num_envs, 1))
        self.initial_noise = float(initial_noise)
        self.torque_limit = self.sims.scene.torque_limit
        self.single_action_space = _action_space(brake)
        self.single_observation_space = spaces.Box(_LOW, _HIGH, dtype=np.float64)
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self._needs_reset = np.zeros(num_envs, dtype=bool)

    def _obs(self, measured):
        return np.concatenate([measured, self.target], axis=1)

    def _initial(self, which):
        states = self.sims.initial_states()
        if self.initial_noise:
            n = self.initial_noise
            states[which, :2] += self.np_random.uniform(-n, n, size=(int(which.sum()), 2))
        return states

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        everyone = np.ones(self.num_envs, dtype=bool)
        seeds = self.np_random.integers(2**62, size=self.num_envs)
        measured = self.sims.reset(self._initial(everyone), everyone, seeds)
        self._needs_reset[:] = False
        return self._obs(measured), {}

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        torques = np.clip(a[:, 0], -1.0, 1.0) * self.torque_limit
        brakes = (a[:, 1] > 0) if self.brake else np.zeros(self.num_envs, dtype=bool)
        again = self._needs_reset.copy()
        if again.any():
            seeds = self.np_random.integers(2**62, size=self.num_envs)
            self.sims.reset(self._initial(again), again, seeds)
        measured, diverged = self.sims.step(torques, brakes, ~again)
        state = self.sims.states()
        error = (state[:, 0] - self.target[:, 0]) ** 2 + (state[:, 1] - self.target[:, 1]) ** 2
        rewards = np.where(again, 0.0, -error - 0.01 * a[:, 0] ** 2)
        terminated = diverged & ~again
        truncated = self.sims.done() & ~terminated & ~again
        self._needs_reset = terminated | truncated
        return self._obs(measured), rewards, terminated, truncated, {}


def _make_vec(num_envs=1, **kwargs):
    return ArmVectorEnv(num_envs, **kwargs)


gymnasium.register(
    "underarm/Arm-v0",
    entry_point=ArmEnv,
    vector_entry_point=_make_vec,
    disable_env_checker=False,
)
gymnasium.register(
    "underarm/ArmBrake-v0",
    entry_point=ArmEnv,
    vector_entry_point=_make_vec,
    kwargs={"brake": True},
)
