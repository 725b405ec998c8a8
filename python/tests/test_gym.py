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


def test_without_a_brake_action_the_brake_follows_the_scene(scenes):
    # pd_setpoint.toml: `[brake] initially = "holding"`. The agent turns joint 1 with torques
    # the brake's 12 N m holds against: joint 2 stays where it started, pi/6 off link 1.
    env = gymnasium.make("underarm/Arm-v0", scene=scenes / "pd_setpoint.toml")
    env.reset(seed=1)
    env.action_space.seed(1)
    for _ in range(500):
        env.step(0.2 * env.action_space.sample())
    trace = env.unwrapped.sim.trace()
    assert set(trace["brake_cmd"].tolist()) == {"engage"}
    assert set(trace["brake_state"].tolist()) == {"holding"}
    assert np.abs(trace["psi"] - np.pi / 6).max() < 1e-6
    assert np.ptp(trace["phi"]) > 0.01, "joint 1 moved"
    # A scene whose brake starts released keeps it released.
    text = (scenes / "pd_setpoint.toml").read_text()
    released = underarm.Scene.from_toml(text.replace('"holding"', '"released"'))
    env = gymnasium.make("underarm/Arm-v0", scene=released)
    env.reset(seed=1)
    env.step(np.array([0.2], dtype=np.float32))
    assert env.unwrapped.sim.trace()["brake_cmd"].tolist() == ["release"]


def test_the_vector_env_keeps_the_scenes_brake_too(scenes):
    venv = make_vec(scenes / "pd_setpoint.toml", 2)
    venv.reset(seed=0)
    for _ in range(200):
        _, _, terminated, _, _ = venv.step(np.full((2, 1), 0.2, dtype=np.float32))
        assert not terminated.any()
    psi = venv.unwrapped.sims.states()[:, 1]
    assert np.abs(psi - np.pi / 6).max() < 1e-6, "joint 2 held where it started"


def renderer_or_skip():
    """Skips where no graphics adapter is found, unless UNDERARM_REQUIRE_GPU asks for one."""
    import os

    try:
        underarm._underarm.Renderer(8, 8)
    except RuntimeError as e:
        required = os.environ.get("UNDERARM_REQUIRE_GPU", "0") not in ("", "0")
        if "no graphics adapter" in str(e) and not required:
            pytest.skip(str(e))
        raise


def near(pixel, rgb, tol=40):
    return int(np.abs(pixel.astype(int) - np.array(rgb)).max()) <= tol


def test_render_returns_an_rgb_array_of_the_arm(scenes):
    renderer_or_skip()
    env = gymnasium.make(
        "underarm/Arm-v0",
        scene=scenes / "pd_setpoint.toml",
        target=(-np.pi / 2, 0.0),
        render_mode="rgb_array",
    )
    check_env(env.unwrapped)
    env.reset(seed=0)
    env.step(np.array([0.0], dtype=np.float32))
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    # The base sits at the centre, the arm's reach over 45 % of the height: link 1 (blue) runs
    # right from it at phi = 0, nothing left of it, the target's ghost (grey) straight down;
    # link 2 (orange) and the brake disk, red while it holds, are drawn.
    cx, cy = 320, 240
    background = [250, 250, 247]
    assert near(frame[cy, cx + 40], [31, 90, 180]), frame[cy, cx + 40]
    assert near(frame[cy, cx - 40], background), frame[cy, cx - 40]
    ghost = frame[cy + 60, cx].astype(int)
    assert ghost.max() - ghost.min() <= 5 and ghost.max() < 230, ghost
    colours = frame.reshape(-1, 3).astype(int)
    count = lambda rgb: int((np.abs(colours - rgb).max(axis=1) <= 10).sum())
    assert count([220, 110, 20]) > 100, "link 2"
    assert count([210, 40, 40]) > 50, "the brake disk, holding"
    assert count([60, 170, 90]) == 0, "no released brake"
    # Turned to phi = pi/2, link 1 points up.
    env.unwrapped.sim.state = (np.pi / 2, np.pi / 6, 0.0, 0.0)
    frame = env.render()
    assert near(frame[cy - 40, cx], [31, 90, 180]) and near(frame[cy, cx + 40], background)


def test_the_vector_env_renders_one_frame_per_arm(scene):
    renderer_or_skip()
    venv = gymnasium.make_vec(
        "underarm/Arm-v0",
        num_envs=3,
        vectorization_mode="vector_entry_point",
        scene=scene,
        render_mode="rgb_array",
    )
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 3
    assert all(f.shape == (240, 320, 3) and f.dtype == np.uint8 for f in frames)


def test_human_mode_draws_in_a_window_where_there_is_a_display(scene):
    import os

    if not os.environ.get("DISPLAY"):
        pytest.skip("no display (run under xvfb-run for this test)")
    renderer_or_skip()
    env = gymnasium.make("underarm/Arm-v0", scene=scene, render_mode="human")
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.array([0.1], dtype=np.float32))
    assert env.unwrapped.render() is None
    env.close()
