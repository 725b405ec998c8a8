"""Gymnasium environments of the underarm arm. Importing this module registers:

- ``underarm/Arm-v0``: the joint-1 torque is the action;
- ``underarm/ArmBrake-v0``: the same, with the joint-2 brake as a second action.

``gymnasium.make("underarm/Arm-v0", scene=...)`` takes a scene file's path or an
`underarm.Scene`. The agent is the controller: the scene's `[controller]` is not used, everything
else (arm, sensors, brake, actuator, duration) is.

- Action: ``[a]``, ``a`` in [-1, 1]: the joint-1 torque as a fraction of the actuator's limit
  (`actuator.torque_limit`). The brake follows the scene: engaged throughout where ``[brake]
  initially = "holding"``, released otherwise. ``ArmBrake-v0`` (``brake=True``) asks for it:
  ``[a, b]``, and ``b > 0`` engages it.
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
- ``render_mode="rgb_array"``: ``render()`` returns the arm now as an RGB array ``(height,
  width, 3)`` of ``uint8`` (``render_size=(width, height)``, default 640x480), drawn by
  underarm's renderer off-screen (a GPU, or Mesa's lavapipe on the CPU: no display needed): the
  links, the brake disk coloured by its state (red holding, green released), the torque, the
  end point's last second and the target as a grey ghost arm. ``render_mode="human"`` shows
  the same frame in a window (tkinter) after every reset and step; it is offered where there
  is a display (``DISPLAY`` or ``WAYLAND_DISPLAY`` set, or macOS and Windows).

`ArmVectorEnv` (``gymnasium.make_vec("underarm/Arm-v0", num_envs=N, vectorization_mode=
"vector_entry_point")``) steps N arms per call in Rust (`underarm.VecSim`); its ``render()``
gives one frame per arm (``render_size`` default 320x240), and its window shows them in rows of
four.

The vertical double pendulum, one motor (`DoublePendulumEnv`, `DoublePendulumVectorEnv`):

- ``underarm/Pendubot-v0``: joint 1 driven, joint 2 free (or passive), as
  ``scenes/pendubot/*.toml``;
- ``underarm/Acrobot-v0``: joint 2 driven, joint 1 free (or passive), as
  ``scenes/acrobot/*.toml``.

``gymnasium.make("underarm/Pendubot-v0", scene="scenes/pendubot/swingup.toml",
task="swingup")``: the scene gives the arm, ``[plant] gravity`` and ``down``, the sensors, the
actuator and the duration; its ``[controller]`` and ``[initial]`` are not used, a ``[brake]`` is
released throughout. A scene whose
driven joints are not the robot's, or without gravity, is refused (``ValueError``).

- ``task="swingup"`` (default): from hanging at rest (``phi = down``, ``psi = 0``), plus a
  uniform perturbation of both angles by up to ``initial_noise`` rad (default 0);
  ``task="balance"``: from the top (``phi = down + pi``, ``psi = 0``) with both angles off by a
  uniform draw of up to ``initial_noise`` rad (default 0.05), at rest. Both from the env's
  generator: a seeded reset is deterministic.
- Action: ``[a]``, ``a`` in [-1, 1]: the motor's torque (the pendubot's joint 1, the acrobot's
  joint 2) as a fraction of ``actuator.torque_limit``.
- Observation: ``[phi - phi_goal, psi, phi_dot, psi_dot]`` as the sensors read them, the angles
  wrapped to [-pi, pi) (rad, rad/s; the rates within the plant's runaway speed, 1e4 rad/s):
  the upright goal ``(down + pi, 0)`` is the origin.
- Reward: dfki's quadratic cost to the goal (`double_pendulum`'s
  ``analysis/benchmark.py``, ``compute_cost`` in mode ``"free"``, with the weights of its
  ``leaderboard/*/robustness_v1/benchmark_controller.py``, commit 1e8544e6): each step
  ``-(e^T Q e + R u^2) / steps``, with ``e`` the true state's wrapped error from the goal,
  ``u`` the motor's command in N m, ``Q = diag(1, 1, 0.01, 0.01)``, ``R = 1`` and ``steps`` the
  scene's control periods; at the scene's duration ``-e^T Qf e`` more, ``Qf = diag(100, 100,
  10, 10)``. An episode's return is minus dfki's cost: the running cost's mean plus the final
  cost (`dfki_cost`).
- Termination: the plant diverged. Truncation: at the scene's duration.
- ``render_mode="rgb_array"`` as for Arm-v0, the goal drawn as the ghost arm.

``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")`` steps N of them in Rust.
"""

import os
import sys

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import Diverged, Sim, VecSim, _scene, _underarm

__all__ = [
    "ArmEnv",
    "ArmVectorEnv",
    "DoublePendulumEnv",
    "DoublePendulumVectorEnv",
    "default_reward",
    "dfki_cost",
]

_LOW = np.full(6, -np.inf)
_HIGH = np.full(6, np.inf)


def default_reward(env, action):
    """``-((phi - phi_target)^2 + (psi - psi_target)^2) - 0.01 a^2`` on the true state."""
    phi, psi, _, _ = env.state
    phi_t, psi_t = env.target
    return -((phi - phi_t) ** 2 + (psi - psi_t) ** 2) - 0.01 * float(action[0]) ** 2


def _action_space(brake):
    return spaces.Box(-1.0, 1.0, shape=(2 if brake else 1,), dtype=np.float32)


def _has_display():
    """Whether a window can open: always on macOS and Windows, elsewhere with an X or Wayland
    display."""
    return sys.platform in ("darwin", "win32") or bool(
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    )


_NO_MODE = 'render() without a render_mode: make the env with render_mode="rgb_array"'

# "human" where a display exists (Gymnasium's checker tries every mode listed).
_RENDER_MODES = ["rgb_array", *(["human"] if _has_display() else [])]


def _render_mode(mode):
    if mode == "human" and not _has_display():
        raise RuntimeError(
            'render_mode="human" needs a display (DISPLAY or WAYLAND_DISPLAY); "rgb_array" needs none'
        )
    if mode is not None and mode not in ("rgb_array", "human"):
        raise ValueError(f'expected render_mode None, "rgb_array" or "human", got {mode!r}')
    return mode


class _Window:
    """A window showing frames (``render_mode="human"``)."""

    def __init__(self, title):
        try:
            import tkinter

            self._tk = tkinter.Tk()
        except Exception as e:  # no tkinter, or no display: TclError
            raise RuntimeError(f'render_mode="human" needs a display and tkinter: {e}') from e
        self._tkinter = tkinter
        self._tk.title(title)
        self._label = tkinter.Label(self._tk)
        self._label.pack()
        self._image = None

    def show(self, frame):
        h, w, _ = frame.shape
        ppm = b"P6 %d %d 255\n" % (w, h) + frame.tobytes()
        # The label shows the image only while a reference to it is kept.
        self._image = self._tkinter.PhotoImage(data=ppm, format="PPM")
        self._label.configure(image=self._image)
        self._tk.update()

    def close(self):
        self._tk.destroy()


def _tiled(frames):
    """Frames side by side, in rows of at most four (the vector env's window)."""
    cols = min(4, len(frames))
    blank = np.full_like(frames[0], 255)
    rows = [frames[i : i + cols] for i in range(0, len(frames), cols)]
    rows[-1] = [*rows[-1], *[blank] * (cols - len(rows[-1]))]
    return np.concatenate([np.concatenate(r, axis=1) for r in rows], axis=0)


def _initial(sim, rng, noise):
    """The scene's initial state with the angles perturbed uniformly by up to `noise` rad."""
    phi, psi, phi_dot, psi_dot = sim.initial
    if noise:
        phi, psi = phi + rng.uniform(-noise, noise), psi + rng.uniform(-noise, noise)
    return (phi, psi, phi_dot, psi_dot)


def _set_up_rendering(env, render_mode, render_size, control_period, title):
    """Sets ``env``'s ``render_mode``, ``metadata["render_fps"]`` (one frame a control period),
    ``render_size``, its off-screen renderer (either mode) and its window (``human`` only)."""
    env.render_mode = _render_mode(render_mode)
    env.metadata = {**env.metadata, "render_fps": 1.0 / control_period}
    env.render_size = tuple(int(x) for x in render_size)
    env._renderer = None if env.render_mode is None else _underarm.Renderer(*env.render_size)
    env._window = _Window(title) if env.render_mode == "human" else None


def _close_window(env):
    if env._window is not None:
        env._window.close()
        env._window = None


class ArmEnv(gymnasium.Env):
    """One arm; see the module's documentation."""

    metadata = {"render_modes": _RENDER_MODES}

    def __init__(
        self,
        scene,
        target=(0.0, 0.0),
        brake=False,
        reward=None,
        initial_noise=0.0,
        render_mode=None,
        render_size=(640, 480),
    ):
        self.sim = Sim(_scene(scene))
        self.brake = brake
        # The brake command when the action has none: the scene's.
        self.scene_brake = self.sim.initial_brake
        self.target = tuple(float(x) for x in target)
        self.reward_fn = reward or default_reward
        self.initial_noise = float(initial_noise)
        self.torque_limit = self.sim.scene.torque_limit
        self.action_space = _action_space(brake)
        self.observation_space = spaces.Box(_LOW, _HIGH, dtype=np.float64)
        self.measurement = None
        _set_up_rendering(
            self, render_mode, render_size, self.sim.scene.control_period,
            f"underarm: {self.sim.scene.name}",
        )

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
        if self.render_mode == "human":
            self.render()
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        torque = float(np.clip(a[0], -1.0, 1.0)) * self.torque_limit
        if self.brake:
            brake = "engage" if a[1] > 0 else "release"
        else:
            brake = self.scene_brake
        terminated = False
        try:
            self.measurement = self.sim.step(torque, brake)
        except Diverged:
            terminated = True
        reward = float(self.reward_fn(self, a))
        if self.render_mode == "human":
            self.render()
        return self._obs(), reward, terminated, self.sim.done and not terminated, {"t": self.sim.t}

    def render(self):
        """The arm now (``rgb_array``: the RGB array; ``human``: shown in the window)."""
        if self.render_mode is None:
            gymnasium.logger.warn(_NO_MODE)
            return None
        frame = self._renderer.frame(self.sim, self.target)
        if self.render_mode == "human":
            self._window.show(frame)
            return None
        return frame

    def close(self):
        _close_window(self)


class ArmVectorEnv(VectorEnv):
    """`num_envs` arms of one scene, stepped together in Rust; autoreset on the next step."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": _RENDER_MODES}

    def __init__(
        self,
        num_envs,
        scene,
        target=(0.0, 0.0),
        brake=False,
        initial_noise=0.0,
        render_mode=None,
        render_size=(320, 240),
    ):
        scene = _scene(scene)
        self.sims = VecSim(scene, num_envs)
        self.num_envs = num_envs
        self.brake = brake
        self.scene_brake = Sim(scene).initial_brake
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
        _set_up_rendering(
            self, render_mode, render_size, scene.control_period,
            f"underarm: {scene.name} x {num_envs}",
        )

    def render(self):
        """Every arm now (``rgb_array``: a tuple of RGB arrays, one per arm; ``human``: side by
        side in the window)."""
        if self.render_mode is None:
            gymnasium.logger.warn(_NO_MODE)
            return None
        frames = tuple(self._renderer.frames(self.sims, self.target))
        if self.render_mode == "human":
            self._window.show(_tiled(frames))
            return None
        return frames

    def close_extras(self, **kwargs):
        _close_window(self)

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
        if self.render_mode == "human":
            self.render()
        return self._obs(measured), {}

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        torques = np.clip(a[:, 0], -1.0, 1.0) * self.torque_limit
        if self.brake:
            brakes = a[:, 1] > 0
        else:
            brakes = np.full(self.num_envs, self.scene_brake == "engage")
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
        if self.render_mode == "human":
            self.render()
        return self._obs(measured), rewards, terminated, truncated, {}


# dfki's cost weights (double_pendulum, leaderboard/*/robustness_v1/benchmark_controller.py,
# commit 1e8544e6): the state's [pos1, pos2, vel1, vel2], the torque, the final state.
_Q = np.array([1.0, 1.0, 0.01, 0.01])
_R = 1.0
_QF = np.array([100.0, 100.0, 10.0, 10.0])

# The robots: which joint each drives (0: joint 1, 1: joint 2).
_MOTOR = {"pendubot": 0, "acrobot": 1}
_TASKS = ("swingup", "balance")
# The default `initial_noise` of each task, rad.
_INITIAL_NOISE = {"swingup": 0.0, "balance": 0.05}

# The rates' bound, rad/s: the plant's runaway speed (`RUNAWAY_SPEED`, app/src/plant/mod.rs),
# beyond which it has diverged.
_MAX_RATE = 1e4
_PENDULUM_HIGH = np.array([np.pi, np.pi, _MAX_RATE, _MAX_RATE])
_PENDULUM_LOW = -_PENDULUM_HIGH


def _wrap(x):
    """Angles to [-pi, pi)."""
    return (np.asarray(x) + np.pi) % (2 * np.pi) - np.pi


def _quadratic(e, w):
    """``e^T diag(w) e`` of each row of `e`, summed in the same order whatever the rows (a
    vectorized env's rewards equal a single env's bit for bit)."""
    return sum(w[j] * e[:, j] ** 2 for j in range(4))


def dfki_cost(errors, torques, final_error):
    """dfki's cost of a run (`compute_cost`, mode ``"free"``): the mean over the steps of ``e^T
    Q e + R u^2`` plus ``e_f^T Qf e_f``; `errors` ``(steps, 4)`` the wrapped errors from the goal,
    `torques` ``(steps,)`` N m, `final_error` ``(4,)``."""
    errors, torques = np.asarray(errors), np.asarray(torques)
    running = (_quadratic(errors, _Q) + _R * torques**2).mean()
    return float(running + _quadratic(np.asarray(final_error).reshape(1, 4), _QF)[0])


class _Pendulum:
    """A scene checked for a robot and a task: the motor, the hanging and the goal states."""

    def __init__(self, scene, robot, task, initial_noise):
        if robot not in _MOTOR:
            raise ValueError(f"expected robot 'pendubot' or 'acrobot', got {robot!r}")
        if task not in _TASKS:
            raise ValueError(f"expected task 'swingup' or 'balance', got {task!r}")
        self.scene, self.robot, self.task = scene, robot, task
        self.motor = _MOTOR[robot]
        modes = [scene.get("arm.joint1.mode"), scene.get("arm.joint2.mode")]
        driven = [m == "motor" for m in modes]
        if driven != [i == self.motor for i in range(2)]:
            raise ValueError(
                f"the {robot} drives joint {self.motor + 1} only; scene {scene.file!r} has "
                f"[arm.joint1] mode = {modes[0]!r}, [arm.joint2] mode = {modes[1]!r}"
            )
        if not scene.get("plant.gravity") > 0:
            raise ValueError(f"the {robot} needs gravity: scene {scene.file!r} has [plant] gravity = 0")
        down = scene.get("plant.down")
        self.hanging = np.array([down, 0.0, 0.0, 0.0])
        self.goal = np.array([down + np.pi, 0.0, 0.0, 0.0])
        noise = _INITIAL_NOISE[task] if initial_noise is None else float(initial_noise)
        self.initial_noise = noise
        self.torque_limit = scene.torque_limit
        self.steps = scene.steps

    def initial(self, rng, n):
        """`n` initial states, ``(n, 4)``, drawn from `rng`."""
        start = self.goal if self.task == "balance" else self.hanging
        states = np.tile(start, (n, 1))
        if self.initial_noise:
            states[:, :2] += rng.uniform(-self.initial_noise, self.initial_noise, size=(n, 2))
        return states

    def torques(self, actions):
        """The motors' commands ``(n, 2)`` (joint 1's, joint 2's) for actions ``(n, 1)``."""
        t = np.zeros((len(actions), 2))
        t[:, self.motor] = np.clip(actions[:, 0], -1.0, 1.0) * self.torque_limit
        return t

    def errors(self, states):
        """The states' errors from the goal, angles wrapped, ``(n, 4)``."""
        e = np.asarray(states, dtype=np.float64) - self.goal
        e[:, :2] = _wrap(e[:, :2])
        return e

    def observations(self, measured):
        return self.errors(measured)

    def rewards(self, states, torques, final):
        """Minus dfki's cost of each step; `final` where the run ends."""
        e = self.errors(states)
        u = torques[:, self.motor]
        r = -(_quadratic(e, _Q) + _R * u**2) / self.steps
        return r - np.where(final, _quadratic(e, _QF), 0.0)


class DoublePendulumEnv(gymnasium.Env):
    """The pendubot or the acrobot, one arm; see the module's documentation."""

    metadata = {"render_modes": _RENDER_MODES}

    def __init__(
        self,
        scene,
        robot,
        task="swingup",
        initial_noise=None,
        render_mode=None,
        render_size=(640, 480),
    ):
        scene = _scene(scene)
        self.pendulum = _Pendulum(scene, robot, task, initial_noise)
        self.sim = Sim(scene)
        self.task = task
        self.action_space = _action_space(False)
        self.observation_space = spaces.Box(_PENDULUM_LOW, _PENDULUM_HIGH, dtype=np.float64)
        self.measurement = None
        _set_up_rendering(
            self, render_mode, render_size, scene.control_period,
            f"underarm: {scene.name} ({robot}, {task})",
        )

    @property
    def state(self):
        """The true state (phi, psi, phi_dot, psi_dot)."""
        return self.sim.state

    @property
    def goal(self):
        """The upright goal (phi, psi, phi_dot, psi_dot)."""
        return tuple(self.pendulum.goal)

    def _obs(self):
        m = self.measurement
        obs = self.pendulum.observations([[m.phi, m.psi, m.phi_dot, m.psi_dot]])[0]
        return np.clip(obs, _PENDULUM_LOW, _PENDULUM_HIGH)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        sensor_seed = int(self.np_random.integers(2**62))
        state = tuple(float(x) for x in self.pendulum.initial(self.np_random, 1)[0])
        self.measurement = self.sim.reset(state, seed=sensor_seed)
        if self.render_mode == "human":
            self.render()
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(1, -1)
        torques = self.pendulum.torques(a)
        terminated = False
        try:
            self.measurement = self.sim.step(float(torques[0, 0]), "release", float(torques[0, 1]))
        except Diverged:
            terminated = True
        truncated = self.sim.done and not terminated
        reward = self.pendulum.rewards([self.sim.state], torques, np.array([truncated]))[0]
        if self.render_mode == "human":
            self.render()
        return self._obs(), float(reward), terminated, truncated, {"t": self.sim.t}

    def render(self):
        """The arm now (``rgb_array``: the RGB array; ``human``: shown in the window)."""
        if self.render_mode is None:
            gymnasium.logger.warn(_NO_MODE)
            return None
        frame = self._renderer.frame(self.sim, tuple(self.pendulum.goal[:2]))
        if self.render_mode == "human":
            self._window.show(frame)
            return None
        return frame

    def close(self):
        _close_window(self)


class DoublePendulumVectorEnv(VectorEnv):
    """`num_envs` pendubots or acrobots of one scene, stepped together in Rust; autoreset on the
    next step."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": _RENDER_MODES}

    def __init__(
        self,
        num_envs,
        scene,
        robot,
        task="swingup",
        initial_noise=None,
        render_mode=None,
        render_size=(320, 240),
    ):
        scene = _scene(scene)
        self.pendulum = _Pendulum(scene, robot, task, initial_noise)
        self.sims = VecSim(scene, num_envs)
        self.num_envs = num_envs
        self.task = task
        self.single_action_space = _action_space(False)
        self.single_observation_space = spaces.Box(
            _PENDULUM_LOW, _PENDULUM_HIGH, dtype=np.float64
        )
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self._needs_reset = np.zeros(num_envs, dtype=bool)
        self._release = np.zeros(num_envs, dtype=bool)
        _set_up_rendering(
            self, render_mode, render_size, scene.control_period,
            f"underarm: {scene.name} ({robot}, {task}) x {num_envs}",
        )

    def render(self):
        """Every arm now (``rgb_array``: a tuple of RGB arrays, one per arm; ``human``: side by
        side in the window)."""
        if self.render_mode is None:
            gymnasium.logger.warn(_NO_MODE)
            return None
        goals = np.tile(self.pendulum.goal[:2], (self.num_envs, 1))
        frames = tuple(self._renderer.frames(self.sims, goals))
        if self.render_mode == "human":
            self._window.show(_tiled(frames))
            return None
        return frames

    def close_extras(self, **kwargs):
        _close_window(self)

    def _obs(self, measured):
        return np.clip(self.pendulum.observations(measured), _PENDULUM_LOW, _PENDULUM_HIGH)

    def _initial(self, which):
        states = self.sims.initial_states()
        states[which] = self.pendulum.initial(self.np_random, int(which.sum()))
        return states

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        everyone = np.ones(self.num_envs, dtype=bool)
        seeds = self.np_random.integers(2**62, size=self.num_envs)
        measured = self.sims.reset(self._initial(everyone), everyone, seeds)
        self._needs_reset[:] = False
        if self.render_mode == "human":
            self.render()
        return self._obs(measured), {}

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        torques = self.pendulum.torques(a)
        again = self._needs_reset.copy()
        if again.any():
            seeds = self.np_random.integers(2**62, size=self.num_envs)
            self.sims.reset(self._initial(again), again, seeds)
        measured, diverged = self.sims.step(
            np.ascontiguousarray(torques[:, 0]),
            self._release,
            ~again,
            np.ascontiguousarray(torques[:, 1]),
        )
        terminated = diverged & ~again
        truncated = self.sims.done() & ~terminated & ~again
        rewards = self.pendulum.rewards(self.sims.states(), torques, truncated)
        rewards = np.where(again, 0.0, rewards)
        self._needs_reset = terminated | truncated
        if self.render_mode == "human":
            self.render()
        return self._obs(measured), rewards, terminated, truncated, {}


def _make_pendulum_vec(num_envs=1, **kwargs):
    return DoublePendulumVectorEnv(num_envs, **kwargs)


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
gymnasium.register(
    "underarm/Pendubot-v0",
    entry_point=DoublePendulumEnv,
    vector_entry_point=_make_pendulum_vec,
    kwargs={"robot": "pendubot"},
)
gymnasium.register(
    "underarm/Acrobot-v0",
    entry_point=DoublePendulumEnv,
    vector_entry_point=_make_pendulum_vec,
    kwargs={"robot": "acrobot"},
)
