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
"""

import os
import sys

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import Diverged, Sim, VecSim, _scene, _underarm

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
        self.render_mode = _render_mode(render_mode)
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.sim.scene.control_period}
        self._renderer = None
        self._window = None
        self.render_size = tuple(int(x) for x in render_size)
        if self.render_mode is not None:
            self._renderer = _underarm.Renderer(*self.render_size)
        if self.render_mode == "human":
            self._window = _Window(f"underarm: {self.sim.scene.name}")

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
        if self._window is not None:
            self._window.close()
            self._window = None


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
        self.render_mode = _render_mode(render_mode)
        self.metadata = {**self.metadata, "render_fps": 1.0 / scene.control_period}
        self.render_size = tuple(int(x) for x in render_size)
        self._renderer = None
        self._window = None
        if self.render_mode is not None:
            self._renderer = _underarm.Renderer(*self.render_size)
        if self.render_mode == "human":
            self._window = _Window(f"underarm: {scene.name} x {num_envs}")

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
        if self._window is not None:
            self._window.close()
            self._window = None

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
