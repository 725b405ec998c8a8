"""`underarm.Sim`: a scene stepped from Python, sense then apply."""

import numpy as np
import pytest

import underarm
from test_controller import FIXED


def test_a_sim_stepped_by_hand_gives_the_runs_trace_and_summary(scenes):
    scene = underarm.Scene.load(scenes / "pd_setpoint.toml")
    sim = underarm.Sim(scene)
    m = sim.reset()
    assert (m.step, m.t) == (0, 0.0)
    while not sim.done:
        m = sim.step(60.0 * (1.0 - m.phi) - 8.0 * m.phi_dot, "engage")
    assert m.step == 2000 and sim.t == pytest.approx(2.0)
    run = underarm.run(scene)
    trace = sim.trace()
    for c in FIXED:
        assert trace[c].tobytes() == run.trace[c].tobytes(), c
    assert set(trace["phase"]) == {"external"}
    summary, expected = sim.summary(), run.summary
    for k in ["steps", "duration", "final_state", "peak_torque", "brake_slipped", "diverged"]:
        assert summary[k] == expected[k], k


def test_the_true_state_can_be_read_and_set(scenes):
    sim = underarm.Sim(underarm.Scene.load(scenes / "pd_setpoint.toml"))
    sim.reset(state=(0.5, 0.25, 0.0, 0.0))
    assert sim.state == (0.5, 0.25, 0.0, 0.0)
    sim.state = (0.1, 0.2, 0.0, 0.0)
    assert sim.state == (0.1, 0.2, 0.0, 0.0)
    sim.apply(0.0)
    m = sim.sense()
    assert m.step == 1 and abs(m.phi - 0.1) < 1e-4 and abs(m.psi - 0.2) < 1e-3


def test_scene_keys_are_read_and_set_with_their_types_and_checked(scenes):
    scene = underarm.Scene.load(scenes / "pd_setpoint.toml")
    assert scene.get("controller.kp") == 60.0
    assert scene.get("arm.link1.mass") == 1.0  # left to its default
    assert not scene.is_set("arm.link1.mass") and scene.is_set("controller.kp")
    scene.set("controller.kp", 30)  # an int where a float was: stays a float
    assert scene.get("controller.kp") == 30.0 and isinstance(scene.get("controller.kp"), float)
    assert "kp = 30.0" in scene.to_toml()
    scene.set("arm.link2.mass", 2.0)
    assert scene.get("arm.link2.mass") == 2.0
    with pytest.raises(underarm.SceneError) as e:
        scene.set("arm.link2.mass", -1.0)
    assert e.value.key == "arm.link2.mass"
    assert scene.get("arm.link2.mass") == 2.0, "a refused value leaves the scene as it was"
    with pytest.raises(underarm.SceneError) as e:
        scene.set("controller.kpp", 1.0)
    assert e.value.key == "controller.kpp"


@pytest.mark.parametrize("initially, brake", [("holding", "engage"), ("released", "release")])
def test_apply_without_a_brake_command_commands_the_scenes_brake(scenes, initially, brake):
    scene = underarm.Scene.load(scenes / "pd_setpoint.toml")
    scene.set("brake.initially", initially)
    sim = underarm.Sim(scene)
    sim.reset()
    for _ in range(3):
        sim.apply(0.5)
    assert sim.trace()["brake_cmd"].tolist() == [brake] * 3
    sim.apply(0.5, "release" if brake == "engage" else "engage")
    assert sim.trace()["brake_cmd"][-1] != brake


VEC_SCENE = """
name = "vec-arms"
duration = 0.4
[sensors]
phi_noise = 1e-4
psi_noise = 1e-4
[brake]
holding_torque = 0.2
"""


@pytest.mark.parametrize("plant", ["rapier", "analytic"])
def test_vec_sim_arms_held_or_reset_move_as_each_alone(plant):
    # Five arms stepped together, each held (inactive) for some periods and arm 2 restarted
    # half-way from another state and seed: every arm's readings, state and trace bit for bit
    # those of a Sim of its own given the same calls, a held arm exactly where it was.
    scene = underarm.Scene.from_toml(VEC_SCENE + f'[plant]\nengine = "{plant}"\ngravity = 9.81\n')
    n, steps = 5, 300
    rng = np.random.default_rng(7)
    torques = rng.uniform(-3, 3, size=(steps, n))
    brakes = rng.uniform(size=(steps, n)) < 0.3
    vec = underarm.VecSim(scene, n)
    alone = [underarm.Sim(scene) for _ in range(n)]
    for sim in alone:
        sim.reset()
    restart = (0.3, -0.2, 0.1, 0.0)
    for k in range(steps):
        if k == 150:
            which = np.arange(n) == 2
            states = np.tile(restart, (n, 1))
            vec.reset(states, which, np.full(n, 99))
            alone[2].reset(state=restart, seed=99)
        active = (k + 3 * np.arange(n)) % 7 >= 2
        before = vec.states()
        measured, diverged = vec.step(torques[k], brakes[k], active)
        assert not diverged.any()
        after = vec.states()
        for i, sim in enumerate(alone):
            if active[i]:
                sim.apply(float(torques[k, i]), "engage" if brakes[k, i] else "release")
            m = sim.sense()
            assert measured[i].tobytes() == np.array([m.phi, m.psi, m.phi_dot, m.psi_dot]).tobytes()
            assert after[i].tobytes() == np.array(sim.state).tobytes(), (k, i)
            if not active[i]:
                assert after[i].tobytes() == before[i].tobytes(), (k, i)
    for i, sim in enumerate(alone):
        got, expected = vec.trace(i), sim.trace()
        assert list(got) == list(expected)
        assert len(expected["t"]) > 100
        for c in expected:
            assert got[c].tobytes() == expected[c].tobytes(), (i, c)
