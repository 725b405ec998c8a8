"""`underarm.Sim`: a scene stepped from Python, sense then apply."""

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
