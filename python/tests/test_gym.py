"""`underarm/Arm-v0`: Gymnasium's checker, seeded determinism, the vectorized form."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import underarm
import underarm.gym  # noqa: F401 (registers the environments)

SCENE = """
name = "gym-arm"
duration = 1.5
[sensors]
phi_noise = 1e-4
psi_noise = 1e-4
[controller]
kind = "pd"
setpoint = 0
kp = 0
kd = 0
"""


@pytest.fixture
def scene():
    return underarm.Scene.from_toml(SCENE)


def test_the_env_passes_gymnasiums_checker(scene):
    for env_id in ["underarm/Arm-v0", "underarm/ArmBrake-v0"]:
        env = gymnasium.make(env_id, scene=scene, initial_noise=0.1)
        check_env(env.unwrapped, skip_render_check=True)


def test_built_from_a_scene_file_the_action_is_the_torque_over_the_actuators_limit(scenes):
    env = gymnasium.make("underarm/ArmBrake-v0", scene=scenes / "pd_setpoint.toml", target=(1.0, 0.5))
    obs, _ = env.reset(seed=3)
    limit = underarm.Scene.load(scenes / "pd_setpoint.toml").torque_limit
    for action in ([0.5, 1.0], [-2.0, -1.0]):
        obs, *_ = env.step(np.array(action, dtype=np.float32))
    sim = env.unwrapped.sim
    m = sim.sense()
    assert obs.tolist() == [m.phi, m.psi, m.phi_dot, m.psi_dot, 1.0, 0.5]
    trace = sim.trace()
    assert trace["tau_cmd"].tolist() == [0.5 * limit, -limit]
    assert trace["brake_cmd"].tolist() == ["engage", "release"]


def rollout(scene, seed):
    env = gymnasium.make("underarm/Arm-v0", scene=scene, target=(0.5, 0.2), initial_noise=0.1)
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(1000):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert not terminated and not truncated
        out.append(np.append(obs, reward))
    return out


def test_two_seeded_rollouts_of_1000_random_actions_are_identical(scene):
    a, b = rollout(scene, 7), rollout(scene, 7)
    assert all(x.tobytes() == y.tobytes() for x, y in zip(a, b))
    c = rollout(scene, 8)
    assert any(x.tobytes() != y.tobytes() for x, y in zip(a, c)), "the seed matters"


def test_an_episode_is_truncated_at_the_scenes_duration(scene):
    env = gymnasium.make("underarm/Arm-v0", scene=scene, reward=lambda env, a: 1.0)
    env.reset(seed=0)
    steps, truncated, total = 0, False, 0.0
    while not truncated:
        _, reward, terminated, truncated, _ = env.step(np.array([0.3], dtype=np.float32))
        assert not terminated
        total += reward
        steps += 1
    assert steps == scene.steps == 1500
    assert total == 1500.0


def make_vec(scene, n):
    return gymnasium.make_vec(
        "underarm/Arm-v0", num_envs=n, vectorization_mode="vector_entry_point", scene=scene
    )


def test_the_vector_env_steps_each_arm_as_one_sim_would():
    # Noise-free sensors: each arm's own sensor seed, drawn at reset, changes nothing.
    scene = underarm.Scene.from_toml(SCENE.replace("phi_noise = 1e-4", "").replace("psi_noise = 1e-4", ""))
    n = 4
    actions = np.random.default_rng(0).uniform(-1, 1, size=(200, n, 1)).astype(np.float32)
    venv = make_vec(scene, n)
    obs, _ = venv.reset()
    assert obs.shape == (n, 6)
    got = [obs[:, :4]]
    for a in actions:
        obs, rewards, terminated, truncated, _ = venv.step(a)
        assert rewards.shape == (n,) and not terminated.any() and not truncated.any()
        got.append(obs[:, :4])
    got = np.array(got)
    for i in range(n):
        sim = underarm.Sim(scene)
        m = sim.reset()
        alone = [[m.phi, m.psi, m.phi_dot, m.psi_dot]]
        for a in actions[:, i, 0]:
            m = sim.step(float(np.clip(a, -1.0, 1.0)) * scene.torque_limit)
            alone.append([m.phi, m.psi, m.phi_dot, m.psi_dot])
        assert got[:, i].tobytes() == np.array(alone).tobytes(), i


def test_a_seeded_vector_reset_is_deterministic_and_autoresets_after_truncation(scene):
    a, b = make_vec(scene, 3), make_vec(scene, 3)
    oa, _ = a.reset(seed=11)
    ob, _ = b.reset(seed=11)
    assert oa.tobytes() == ob.tobytes()
    zero = np.zeros((3, 1), dtype=np.float32)
    for _ in range(scene.steps - 1):
        a.step(zero)
    _, _, _, truncated, _ = a.step(zero)
    assert truncated.all()
    obs, rewards, terminated, truncated, _ = a.step(zero)
    assert not truncated.any() and np.array_equal(rewards, np.zeros(3))
