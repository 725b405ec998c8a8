"""`underarm/Pendubot-v0` and `underarm/Acrobot-v0` on the shipped scenes: Gymnasium's checker,
the action sized by the one motor, seeded determinism, the vectorized form, the reward's sign
under LQR and under no torque, and the frames."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import underarm
import underarm.gym  # noqa: F401 (registers the environments)
from underarm.gym import dfki_cost

ROBOTS = {"pendubot": "underarm/Pendubot-v0", "acrobot": "underarm/Acrobot-v0"}


def make(scenes, robot, task, **kwargs):
    return gymnasium.make(ROBOTS[robot], scene=scenes / robot / f"{task}.toml", task=task, **kwargs)


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("task", ["swingup", "balance"])
def test_the_env_passes_gymnasiums_checker_without_a_warning(scenes, robot, task):
    env = make(scenes, robot, task)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    assert env.action_space.shape == (1,) and env.observation_space.shape == (4,)


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_action_drives_the_robots_motor_only(scenes, robot):
    env = make(scenes, robot, "swingup")
    env.reset(seed=0)
    for a in (0.5, -2.0):
        env.step(np.array([a], dtype=np.float32))
    trace = env.unwrapped.sim.trace()
    driven, idle = ("tau1", "tau2") if robot == "pendubot" else ("tau2", "tau1")
    assert trace[driven].tolist() == [2.5, -5.0], "the fraction of the scene's 5 N m, clipped"
    assert trace[idle].tolist() == [0.0, 0.0]


def test_a_scene_of_the_other_robot_is_refused(scenes):
    with pytest.raises(ValueError, match=r"the pendubot drives joint 1 only.*mode = 'free'"):
        gymnasium.make(ROBOTS["pendubot"], scene=scenes / "acrobot" / "balance.toml")
    flat = underarm.Scene.load(scenes / "pendubot" / "balance.toml")
    flat.set("plant.gravity", 0.0)
    with pytest.raises(ValueError, match="needs gravity"):
        gymnasium.make(ROBOTS["pendubot"], scene=flat)


def test_the_tasks_start_hanging_or_seeded_near_the_top(scenes):
    env = make(scenes, "pendubot", "swingup")
    obs, _ = env.reset(seed=0)
    # down = 0: hanging is phi = 0, the goal phi = pi, so the wrapped error is -pi.
    assert env.unwrapped.state == (0.0, 0.0, 0.0, 0.0)
    assert obs.tolist() == [-np.pi, 0.0, 0.0, 0.0]
    env = make(scenes, "pendubot", "balance")
    starts = [env.reset(seed=s)[0][:2] for s in (1, 1, 2)]
    assert starts[0].tobytes() == starts[1].tobytes() != starts[2].tobytes()
    assert all(np.abs(x).max() <= 0.05 + 1e-4 for x in starts), "within 0.05 rad (and a count)"


def rollout(scenes, robot, seed):
    env = make(scenes, robot, "swingup", initial_noise=0.1)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    out = []
    for _ in range(300):
        obs, reward, *_ = env.step(env.action_space.sample())
        out.append(np.append(obs, reward))
    return np.array(out)


@pytest.mark.parametrize("robot", ROBOTS)
def test_two_seeded_rollouts_are_identical(scenes, robot):
    a, b, c = (rollout(scenes, robot, s) for s in (7, 7, 8))
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != c.tobytes(), "the seed matters"


def lqr_gains(scenes, robot):
    """The scene's own LQR gains (`u = -K e`), as its `kind = "lqr"` computes them."""
    return np.array(underarm.run(scenes / robot / "balance.toml").summary["gains"])


def episode(env, policy, seed=3):
    obs, _ = env.reset(seed=seed)
    limit = env.unwrapped.pendulum.torque_limit
    total, done, errors, torques = 0.0, False, [], []
    while not done:
        a = np.clip(policy(obs) / limit, -1.0, 1.0).astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(a)
        total += reward
        done = terminated or truncated
        errors.append(env.unwrapped.pendulum.errors([env.unwrapped.state])[0])
        torques.append(float(a[0]) * limit)
    return total, np.array(errors), np.array(torques)


@pytest.mark.parametrize("robot", ROBOTS)
def test_lqr_balances_for_a_return_near_zero_and_no_torque_falls(scenes, robot):
    env = make(scenes, robot, "balance")
    k = lqr_gains(scenes, robot)
    held, errors, torques = episode(env, lambda obs: -k @ obs)
    # The return is minus dfki's cost of the run.
    assert held == pytest.approx(-dfki_cost(errors, torques, errors[-1]), rel=1e-12)
    assert np.abs(errors[-1, :2]).max() < 1e-3, "balanced at the top"
    fallen, errors, _ = episode(env, lambda obs: np.zeros(1))
    assert np.abs(errors[-1, :2]).max() > 1.0, "fell"
    # The cost of 0.05 rad and the torque that corrects it, against the fall's hanging
    # error of order pi^2 (1 + 100 at the end).
    assert -1.0 < held < 0.0 and fallen < -1000.0


def make_vec(scenes, robot, task, n, **kwargs):
    return gymnasium.make_vec(
        ROBOTS[robot],
        num_envs=n,
        vectorization_mode="vector_entry_point",
        scene=scenes / robot / f"{task}.toml",
        task=task,
        **kwargs,
    )


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_vector_env_steps_each_arm_as_one_env_would(scenes, robot):
    n, steps = 3, 200
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, n, 1)).astype(np.float32)
    venv = make_vec(scenes, robot, "balance", n)
    obs, _ = venv.reset(seed=5)
    assert obs.shape == (n, 4) and venv.action_space.shape == (n, 1)
    got, rewards = [obs], []
    starts = venv.unwrapped.sims.states()
    for a in actions:
        obs, r, terminated, truncated, _ = venv.step(a)
        assert not terminated.any() and not truncated.any()
        got.append(obs)
        rewards.append(r)
    got, rewards = np.array(got), np.array(rewards)
    seeds = np.random.default_rng(5).integers(2**62, size=n)
    for i in range(n):
        env = make(scenes, robot, "balance").unwrapped
        env.reset(seed=0)
        env.measurement = env.sim.reset(tuple(starts[i]), seed=int(seeds[i]))
        alone, alone_r = [env._obs()], []
        for a in actions[:, i]:
            o, r, *_ = env.step(a)
            alone.append(o)
            alone_r.append(r)
        assert got[:, i].tobytes() == np.array(alone).tobytes(), i
        assert rewards[:, i].tobytes() == np.array(alone_r).tobytes(), i


def test_the_vector_env_truncates_at_the_duration_with_the_final_cost_and_autoresets(scenes):
    venv = make_vec(scenes, "acrobot", "balance", 2)
    venv.reset(seed=1)
    zero = np.zeros((2, 1), dtype=np.float32)
    steps = underarm.Scene.load(scenes / "acrobot" / "balance.toml").steps
    for _ in range(steps - 1):
        _, before, _, truncated, _ = venv.step(zero)
        assert not truncated.any()
    _, last, _, truncated, _ = venv.step(zero)
    assert truncated.all() and (last < 100 * before).all(), "the final cost, 100 times the angles'"
    _, rewards, _, truncated, _ = venv.step(zero)
    assert not truncated.any() and np.array_equal(rewards, np.zeros(2))


def renderer_or_skip():
    from test_gym import renderer_or_skip as skip

    skip()


@pytest.mark.parametrize("robot", ROBOTS)
def test_render_draws_the_goal_upright_and_gravity_down(scenes, robot):
    renderer_or_skip()
    env = make(scenes, robot, "balance", render_mode="rgb_array", initial_noise=0.0)
    check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    # At the top (down = 0 drawn at the bottom) link 1 (blue) runs up from the base at the
    # centre, nothing below it.
    cx, cy = 320, 240
    blue, background = np.array([31, 90, 180]), np.array([250, 250, 247])
    assert np.abs(frame[cy - 40, cx].astype(int) - blue).max() <= 40, frame[cy - 40, cx]
    assert np.abs(frame[cy + 60, cx].astype(int) - background).max() <= 40, frame[cy + 60, cx]
    frames = make_vec(scenes, robot, "swingup", 2, render_mode="rgb_array")
    frames.reset(seed=0)
    shots = frames.render()
    assert len(shots) == 2 and all(f.shape == (240, 320, 3) for f in shots)
    # Hanging: link 1 runs down from the base.
    f = shots[0]
    assert np.abs(f[120 + 20, 160].astype(int) - blue).max() <= 40, f[140, 160]
