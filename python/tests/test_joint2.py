"""A joint-2 motor from Python: `Sim.step(torque, brake, torque2=...)` and the trace's tau1, tau2."""

import underarm

ACROBOT = """
name = "acrobot"
duration = 0.2
[arm.joint1]
mode = "free"
[arm.joint2]
mode = "motor"
[actuator]
torque_limit = 0.3
[controller]
kind = "open_loop"
torque = { kind = "step", amplitude = 0.0 }
"""


def test_a_joint2_torque_reaches_a_joint2_motor_and_only_it(tmp_path):
    path = tmp_path / "acrobot.toml"
    path.write_text(ACROBOT)
    sim = underarm.Sim(underarm.Scene.load(path))
    sim.reset()
    while not sim.done:
        sim.step(1.0, "release", torque2=0.5)
    trace = sim.trace()
    # Joint 1 has no motor: its torque is not applied; joint 2's is limited at 0.3 N m.
    assert set(trace["tau1"].tolist()) == {0.0}
    assert set(trace["tau2"].tolist()) == {0.3}
    assert sim.state[1] > 0.01
    # The old signature still works, its joint-2 torque zero.
    sim.reset()
    sim.step(0.0, "release")
    assert sim.trace()["tau2"].tolist() == [0.0]
